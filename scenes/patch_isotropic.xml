<!-- Patch (Yan et al. 2018, Fig. 12) with the isotropic heightfield:
     waveglint render scenes/patch_isotropic.xml -o patch_isotropic.exr (add a PNG with the png option) -->
<scene version="3.0.0">
    <include filename="patch_common.xml"/>

    <shape type="rectangle">
        <!-- [-1, 1]² scaled to 5 cm × 5 cm in the z = 0 plane. -->
        <transform name="to_world">
            <scale value="0.025"/>
        </transform>
        <bsdf type="wave">
            <!-- uv ∈ [0, 1]² spans 5 cm = 50,000 µm; the 1024 µm tile repeats. -->
            <float name="uv_scale" value="50000"/>
            <string name="model" value="rohs"/>
            <float name="coherence" value="10"/>
            <string name="material" value="Al"/>
            <string name="heightfield" value="isotropic"/>
            <integer name="size" value="1024"/>
            <float name="rms_height" value="0.25"/>
            <float name="correlation" value="10"/>
            <integer name="seed" value="1"/>
        </bsdf>
    </shape>
</scene>
