<!-- The Patch scene of Yan et al. 2018 (§6.2, Fig. 12): a 5 cm × 5 cm
     aluminium patch (scene units are metres), the camera looking at its
     centre from 45° elevation, one point light on the opposite side.
     Included by patch_isotropic.xml, patch_brushed.xml, patch_scratched.xml. -->
<scene version="3.0.0">
    <default name="width" value="1280"/>
    <default name="height" value="720"/>
    <default name="spp" value="4"/>
    <default name="intensity" value="0.002"/>
    <!-- The paper's Patch is direct light from its point light; -D integrator=path
         adds indirect light, for a variant with an environment. -->
    <default name="integrator" value="direct"/>
    <integrator type="$integrator"/>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/>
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
        <point name="position" x="0" y="0.085" z="0.085"/>
        <!-- rgb, not spectrum: Mitsuba 3 reads a uniform <spectrum> on an
             emitter as the equal-energy illuminant, whose sRGB is reddish
             (1.20, 0.95, 0.91); waveglint white-balances it to grey. A grey
             <rgb> is the same white light in both. -->
        <rgb name="intensity" value="$intensity"/>
    </emitter>
</scene>
