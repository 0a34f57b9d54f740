<!-- Patch (Yan et al. 2018, Fig. 12) with the isotropic heightfield:
     waveglint render scenes/patch_isotropic.xml -o patch_isotropic.exr (add a PNG with the png option) -->
<scene version="3.0.0">
    <!-- Texels of the heightfield tile (1 µm each): the paper's 8192² maps
         (8.2 mm, Fig. 8), which repeat about six times across the patch.
         Smaller tiles load faster but repeat often enough for a render to
         show their period as a lattice of dots (tests/tile_period.rs). -->
    <default name="hf_size" value="8192"/>
    <include filename="patch_common.xml"/>

    <shape type="rectangle">
        <!-- [-1, 1]² scaled to 5 cm × 5 cm in the z = 0 plane. -->
        <transform name="to_world">
            <scale value="0.025"/>
        </transform>
        <bsdf type="wave">
            <!-- uv ∈ [0, 1]² spans 5 cm = 50,000 µm; the tile (hf_size µm) repeats. -->
            <float name="uv_scale" value="50000"/>
            <string name="model" value="rohs"/>
            <float name="coherence" value="10"/>
            <string name="material" value="Al"/>
            <string name="heightfield" value="isotropic"/>
            <integer name="size" value="$hf_size"/>
            <float name="rms_height" value="0.25"/>
            <float name="correlation" value="10"/>
            <integer name="seed" value="1"/>
        </bsdf>
    </shape>
</scene>
