<!-- Laptop (Yan et al. 2018, §6.2, Fig. 2): a laptop with a roughened
     aluminium (Al) matte finish, an isotropic Gaussian random heightfield,
     its lid open, under one point light and the grey studio environment.
     Look for the coloured glints in the highlight on the deck and the
     rounded edges; optics geometric, the paper's comparison, gives much
     noisier glints. Table 1: 25 spp direct, 1024 indirect.

     Make its files once (the meshes and studio.exr, into scenes/assets):
         waveglint scene generate laptop
     then
         waveglint render scenes/laptop.xml -o laptop.exr
     (add a PNG with the png option, and fewer indirect samples than the
     scene's 25 with spp-indirect). The light's position is a default
     (-D light_x=0.1), which `waveglint animate` varies.

     The keyboard and the screen are dark rectangles laid 0.2 mm above the
     deck and the lid, not recesses cut into them. -->
<scene version="3.0.0">
    <default name="width" value="1280"/>
    <default name="height" value="720"/>
    <default name="spp" value="25"/>
    <!-- Where `waveglint scene generate` wrote the meshes and studio.exr,
         relative to this file. -->
    <default name="assets" value="assets"/>
    <!-- Texels of the heightfield tile (1 µm each). The paper's maps are
         8192² (8.2 mm), used here. -->
    <default name="hf_size" value="8192"/>
    <default name="light_x" value="0.28"/>
    <default name="light_y" value="0.17"/>
    <default name="light_z" value="0.19"/>
    <default name="intensity" value="0.05"/>
    <default name="env_scale" value="0.5"/>
    <!-- How far the lid is open, degrees from closed. -->
    <default name="lid_angle" value="110"/>
    <default name="integrator" value="path"/>
    <integrator type="$integrator"/>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="-0.32, -0.58, 0.36" target="0, 0.03, 0.07" up="0, 0, 1"/>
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

    <!-- The table: 2 m × 2 m of grey. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.28, 0.25"/>
        </bsdf>
    </shape>

    <!-- The aluminium of base and lid. uv are metres of surface (x and y on
         the faces, along and around the rounded edges on the band), the
         heightfield in µm. -->
    <bsdf type="wave" id="aluminium">
        <float name="uv_scale" value="1000000"/>
        <string name="model" value="rohs"/>
        <float name="coherence" value="10"/>
        <string name="material" value="Al"/>
        <string name="heightfield" value="isotropic"/>
        <integer name="size" value="$hf_size"/>
        <float name="rms_height" value="0.25"/>
        <float name="correlation" value="10"/>
        <integer name="seed" value="12"/>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0.02, 0.02, 0.025"/>
    </bsdf>

    <!-- The base: 30 × 21 × 1.5 cm, centred at the origin, raised onto the
         table. -->
    <shape type="ply">
        <string name="filename" value="$assets/laptop_base.ply"/>
        <transform name="to_world">
            <translate z="0.0075"/>
        </transform>
        <ref id="aluminium"/>
    </shape>
    <!-- The keyboard. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.13" y="0.05"/>
            <translate y="0.025" z="0.0152"/>
        </transform>
        <ref id="black"/>
    </shape>

    <!-- The lid: 30 × 21 × 0.7 cm, hinged on the base's back edge. Closed,
         it would lie on the base; it is turned about its back edge by
         lid_angle. -->
    <shape type="ply">
        <string name="filename" value="$assets/laptop_lid.ply"/>
        <transform name="to_world">
            <translate y="-0.105" z="0.0035"/>
            <rotate x="1" angle="-$lid_angle"/>
            <translate y="0.105" z="0.015"/>
        </transform>
        <ref id="aluminium"/>
    </shape>
    <!-- The screen, on the lid's inner face: a bluer black than the
         keyboard's. (Mitsuba 3 merges rectangles with equal BSDFs into one
         mesh, and refuses to merge this flipped one with the keyboard.) -->
    <shape type="rectangle">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale x="0.135" y="0.085"/>
            <translate y="-0.11" z="-0.0002"/>
            <rotate x="1" angle="-$lid_angle"/>
            <translate y="0.105" z="0.015"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.02, 0.02, 0.03"/>
        </bsdf>
    </shape>
</scene>
