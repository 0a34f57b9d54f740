<!-- Cutlery (Yan et al. 2018, §6.2, Fig. 1): a fork, a spoon and a knife
     of silver (Ag) with strong scratches on a table, one point light and the
     grey studio environment ("static grayscale environment lighting", so
     that every colour comes from diffraction). Look for the coloured
     scratches along arcs about the highlights; with optics geometric, the
     paper's comparison, the glints are harsher and cross-shaped.
     Table 1: 9 spp direct, 256 indirect.

     Make its files once (the meshes and studio.exr, into scenes/assets):
         waveglint scene generate cutlery
     then
         waveglint render scenes/cutlery.xml -o cutlery.exr
     (add a PNG with the png option, and fewer indirect samples than the
     scene's 9 with spp-indirect). The light's position is a default
     (-D light_x=0.1), which `waveglint animate` varies. -->
<scene version="3.0.0">
    <default name="width" value="1280"/>
    <default name="height" value="720"/>
    <default name="spp" value="9"/>
    <!-- Where `waveglint scene generate` wrote the meshes and studio.exr,
         relative to this file. -->
    <default name="assets" value="assets"/>
    <!-- Texels of the heightfield tile (1 µm each). The paper's maps are
         8192² (8.2 mm), used here. -->
    <default name="hf_size" value="8192"/>
    <default name="light_x" value="0.0"/>
    <default name="light_y" value="0.26"/>
    <default name="light_z" value="0.22"/>
    <default name="intensity" value="0.05"/>
    <default name="env_scale" value="0.5"/>
    <default name="integrator" value="path"/>
    <integrator type="$integrator"/>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, -0.40, 0.36" target="0, -0.005, 0" up="0, 0, 1"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <!-- Each pixel averages its own samples on the paper's grid
                 (Mitsuba's default would be a gaussian). -->
            <rfilter type="box"/>
        </film>
        <!-- The paper's regular sub-pixel grid. -->
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <emitter type="point">
        <point name="position" x="$light_x" y="$light_y" z="$light_z"/>
        <rgb name="intensity" value="$intensity"/>
    </emitter>
    <emitter type="envmap">
        <string name="filename" value="$assets/studio.exr"/>
        <float name="scale" value="$env_scale"/>
        <!-- The studio's +y up turned to this scene's +z up. -->
        <transform name="to_world">
            <rotate x="1" angle="90"/>
        </transform>
    </emitter>

    <!-- The table: 1 m × 1 m of dark grey cloth. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.08, 0.08, 0.09"/>
        </bsdf>
    </shape>

    <!-- One silver for all three pieces. uv are metres of surface (along
         each piece, across it), the heightfield in µm. -->
    <bsdf type="wave" id="silver">
        <float name="uv_scale" value="1000000"/>
        <string name="model" value="rohs"/>
        <float name="coherence" value="10"/>
        <string name="material" value="Ag"/>
        <string name="heightfield" value="scratched"/>
        <integer name="size" value="$hf_size"/>
        <float name="depth" value="0.2"/>
        <float name="width" value="1"/>
        <float name="length" value="2000"/>
        <float name="noise_rms" value="0.01"/>
        <float name="noise_correlation" value="5"/>
        <integer name="seed" value="11"/>
    </bsdf>

    <!-- Each piece is made along +x from its tip, the mid-surface of its
         flat part at z = 0 (its underside at minus half its thickness):
         turned to point away from the camera (+y), raised by half its
         thickness onto the table, and laid side by side. -->
    <shape type="ply">
        <string name="filename" value="$assets/fork.ply"/>
        <transform name="to_world">
            <rotate z="1" angle="-90"/>
            <translate x="-0.055" y="0.10" z="0.001"/>
        </transform>
        <ref id="silver"/>
    </shape>
    <shape type="ply">
        <string name="filename" value="$assets/spoon.ply"/>
        <transform name="to_world">
            <rotate z="1" angle="-90"/>
            <translate x="0.0" y="0.10" z="0.001"/>
        </transform>
        <ref id="silver"/>
    </shape>
    <shape type="ply">
        <string name="filename" value="$assets/knife.ply"/>
        <transform name="to_world">
            <rotate z="1" angle="-90"/>
            <translate x="0.055" y="0.11" z="0.00125"/>
        </transform>
        <ref id="silver"/>
    </shape>
</scene>
