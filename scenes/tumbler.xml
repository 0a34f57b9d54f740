<!-- Tumbler (Yan et al. 2018, §6.2, Fig. 13): a brushed-metal tumbler on a
     table under two point lights and the grey studio environment. The
     brushed grooves run around the body (the lathe's u follows the
     circumference), so each point light's highlight is a vertical line on
     the body; the paper's Fig. 13 shows the two lines and their coloured
     glints, against the geometric method's wider peaks (optics geometric).
     Table 1: iron (Fe), 25 spp direct, 1024 indirect.

     Make its files once (the mesh and studio.exr, into scenes/assets):
         waveglint scene generate tumbler
     then
         waveglint render scenes/tumbler.xml -o tumbler.exr
     (add a PNG with the png option, and fewer indirect samples than the
     scene's 25 with spp-indirect). The lights' positions are defaults
     (-D light_x=0.1), which `waveglint animate` varies. -->
<scene version="3.0.0">
    <default name="width" value="1280"/>
    <default name="height" value="720"/>
    <default name="spp" value="25"/>
    <!-- Where `waveglint scene generate` wrote the mesh and studio.exr,
         relative to this file. -->
    <default name="assets" value="assets"/>
    <!-- Texels of the heightfield tile (1 µm each). The paper's maps are
         8192² (8.2 mm), used here: it repeats about 31 times around the
         body, where a 2048² tile would repeat 125 times. -->
    <default name="hf_size" value="8192"/>
    <default name="light_x" value="-0.22"/>
    <default name="light_y" value="-0.32"/>
    <default name="light_z" value="0.16"/>
    <default name="light2_x" value="0.26"/>
    <default name="light2_y" value="-0.30"/>
    <default name="light2_z" value="0.12"/>
    <default name="intensity" value="0.05"/>
    <default name="intensity2" value="0.05"/>
    <!-- The grooves' direction in degrees from u: 0 runs them around the
         body, 90 up and down it. -->
    <default name="brush_angle" value="0"/>
    <default name="env_scale" value="0.5"/>
    <default name="integrator" value="path"/>
    <integrator type="$integrator"/>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, -0.45, 0.12" target="0, 0, 0.055" up="0, 0, 1"/>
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
    <emitter type="point">
        <point name="position" x="$light2_x" y="$light2_y" z="$light2_z"/>
        <rgb name="intensity" value="$intensity2"/>
    </emitter>
    <emitter type="envmap">
        <string name="filename" value="$assets/studio.exr"/>
        <float name="scale" value="$env_scale"/>
        <!-- The studio's +y up turned to this scene's +z up. -->
        <transform name="to_world">
            <rotate x="1" angle="90"/>
        </transform>
    </emitter>

    <!-- The table: 1 m × 1 m of grey. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.25, 0.24, 0.22"/>
        </bsdf>
    </shape>

    <!-- The tumbler: 8 cm across, 11 cm tall, about the z axis. uv are
         metres of surface: u = 0.04 φ around the body (exact on the outside
         of the body), v the arc length along the profile. -->
    <shape type="ply">
        <string name="filename" value="$assets/tumbler.ply"/>
        <transform name="to_world">
            <!-- The uv seam (φ = 0, +x) turned to the back. -->
            <rotate z="1" angle="90"/>
        </transform>
        <bsdf type="wave">
            <!-- uv in metres, the heightfield in µm. -->
            <float name="uv_scale" value="1000000"/>
            <string name="model" value="rohs"/>
            <float name="coherence" value="10"/>
            <string name="material" value="Fe"/>
            <string name="heightfield" value="brushed"/>
            <integer name="size" value="$hf_size"/>
            <float name="rms_height" value="0.1"/>
            <float name="length_along" value="200"/>
            <float name="length_across" value="2"/>
            <!-- Grooves along u, around the body: their slopes spread
                 each highlight up and down the body. -->
            <float name="direction" value="$brush_angle"/>
            <float name="noise_rms" value="0.05"/>
            <float name="noise_correlation" value="5"/>
            <integer name="seed" value="13"/>
        </bsdf>
    </shape>
</scene>
