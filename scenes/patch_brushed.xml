<!-- Patch (Yan et al. 2018, Fig. 12) with the brushed heightfield:
     waveglint render scenes/patch_brushed.xml -o patch_brushed.exr (add a PNG with the png option) -->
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
            <string name="heightfield" value="brushed"/>
            <integer name="size" value="$hf_size"/>
            <float name="rms_height" value="0.1"/>
            <float name="length_along" value="200"/>
            <float name="length_across" value="2"/>
            <!-- Grooves along u (the image's horizontal): their slopes
                 spread the highlight into a vertical streak. -->
            <float name="direction" value="0"/>
            <!-- Isotropic noise on top, as the paper adds. -->
            <float name="noise_rms" value="0.05"/>
            <float name="noise_correlation" value="5"/>
            <integer name="seed" value="2"/>
        </bsdf>
    </shape>
</scene>
