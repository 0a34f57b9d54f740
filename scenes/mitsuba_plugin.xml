<!-- The wave BSDF beside standard plugins: a brushed-copper sphere on a
     diffuse floor under an area light and a grey sky. The same file renders
     in waveglint and in Mitsuba 3 with waveglint's plugin:
       waveglint render scenes/mitsuba_plugin.xml -o sphere.exr
       python3 crates/waveglint-py/examples/render_in_mitsuba.py scenes/mitsuba_plugin.xml sphere_mitsuba.exr
     (docs/python.md). The wave BSDF takes its surface in the flat form
     (a "heightfield" generator and its parameters), which Mitsuba's parser
     accepts. -->
<scene version="3.0.0">
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <default name="spp" value="16"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, -3.2, 1.6" target="0, 0, 0.45" up="0, 0, 1"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>

    <emitter type="constant">
        <rgb name="radiance" value="0.3"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="200"/>
            <translate value="0, 1.2, 2.4"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6"/>
        </emitter>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.35, 0.4, 0.45"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="0" z="0.5"/>
        <float name="radius" value="0.5"/>
        <bsdf type="wave">
            <string name="heightfield" value="brushed"/>
            <integer name="size" value="512"/>
            <float name="rms_height" value="0.1"/>
            <!-- µm per unit of the sphere's uv: 2000 µm around and along. -->
            <float name="uv_scale" value="2000"/>
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
</scene>
