"""The Mitsuba 3 plugin: the Patch scene file renders in Mitsuba with the
plugin as in waveglint's renderer, the plugin works beside Mitsuba's own
plugins in the variants it supports, and bad parameters are errors."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import missing

mi = pytest.importorskip("mitsuba") if os.environ.get("WAVEGLINT_CI") != "1" else __import__("mitsuba")

import waveglint as wg  # noqa: E402
import waveglint.mitsuba  # noqa: E402

LLVM_CANDIDATES = [
    "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1",
    "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
    "/usr/lib/x86_64-linux-gnu/libLLVM-18.so",
    "/usr/lib/x86_64-linux-gnu/libLLVM-17.so",
]


def use(variant: str) -> None:
    if variant.startswith("llvm") and "DRJIT_LIBLLVM_PATH" not in os.environ:
        found = [p for p in LLVM_CANDIDATES if os.path.exists(p)]
        if not found:
            missing("LLVM 17 or later (Debian's libllvm19) for Mitsuba's llvm variants")
        os.environ["DRJIT_LIBLLVM_PATH"] = found[0]
    try:
        mi.set_variant(variant)
    except ImportError as e:
        missing(f"Mitsuba variant {variant} ({e})")
    mi.set_log_level(mi.LogLevel.Error)
    waveglint.mitsuba.register()


def read_exr(path) -> np.ndarray:
    return np.array(mi.Bitmap(str(path)), dtype=np.float64)[..., :3]


def blocks(img: np.ndarray, b: int) -> np.ndarray:
    h, w = img.shape[0] // b * b, img.shape[1] // b * b
    return img[:h, :w].reshape(h // b, b, w // b, b, 3).mean(axis=(1, 3))


def test_patch_renders_in_mitsuba_as_in_waveglint(tmp_path, repo, waveglint_bin):
    # The same scene file, 64×36 at its 4 samples a pixel on the regular
    # grid, on a 1024² tile (the paper's 8192² takes seconds to make).
    scene = repo / "scenes" / "patch_isotropic.xml"
    ours_path = tmp_path / "ours.exr"
    subprocess.run(
        [str(waveglint_bin), "render", str(scene), "-D", "width=64", "-D", "height=36", "-D", "hf_size=1024", "-o", str(ours_path)],
        check=True, capture_output=True,
    )
    use("scalar_rgb")
    theirs = np.array(mi.render(mi.load_file(str(scene), width="64", height="36", hf_size="1024")), dtype=np.float64)[..., :3]
    ours = read_exr(ours_path)
    assert theirs.shape == ours.shape == (36, 64, 3)
    # Measured: channel totals within 0.8%, 16×16-pixel blocks within 2.9%
    # (0.7% in L1); single pixels differ by 5% in L1, where the two
    # renderers' samples fall differently on the glints.
    np.testing.assert_allclose(theirs.sum(axis=(0, 1)), ours.sum(axis=(0, 1)), rtol=0.02)
    a, b = blocks(ours, 16), blocks(theirs, 16)
    assert np.abs(a - b).sum() / np.abs(a).sum() < 0.02
    assert (np.abs(a - b) / a).max() < 0.06
    # Not a grey blur: the glints are in both, pixel by pixel.
    assert np.corrcoef(ours[..., 1].ravel(), theirs[..., 1].ravel())[0, 1] > 0.99


def test_global_illumination_agrees_with_waveglint(tmp_path, repo, waveglint_bin):
    # scenes/mitsuba_plugin.xml: the wave sphere lit by an area light and a
    # constant sky, on a diffuse floor, path traced to depth 4 by both.
    # Mitsuba's emitter samples see the full wave BRDF and waveglint's the
    # kernels' lobe (both then weigh BSDF samples of that lobe by MIS).
    # Measured at 80×60 and 16 spp, two seeds: the sphere's and the floor's
    # means agree to 0.5%, the frame's to 2.8% (the area light's speckled
    # highlight on top of the sphere is 20% dimmer in Mitsuba's noisier
    # estimate there).
    scene = repo / "scenes" / "mitsuba_plugin.xml"
    size = {"width": "80", "height": "60", "spp": "16"}
    out = tmp_path / "ours.exr"
    defines = [arg for k, v in size.items() for arg in ("-D", f"{k}={v}")]
    subprocess.run([str(waveglint_bin), "render", str(scene), *defines, "-o", str(out)], check=True, capture_output=True)
    use("llvm_ad_rgb")
    theirs = np.array(mi.render(mi.load_file(str(scene), **size)), dtype=np.float64)[..., :3]
    ours = read_exr(out)
    for name, region, bound in [
        ("sphere", np.s_[20:40, 30:50], 0.02),
        ("floor", np.s_[50:, :], 0.02),
        ("frame", np.s_[:, :], 0.05),
    ]:
        ratio = theirs[region].sum(axis=(0, 1)) / ours[region].sum(axis=(0, 1))
        assert np.abs(ratio - 1).max() < bound, (name, ratio)


ENVMAP_SCENE = """<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -3, 2" target="0, 0, 0.3" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/></film>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    </sensor>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate value="0, 0, 2"/></transform>
        <emitter type="area"><rgb name="radiance" value="4"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.4, 0.5, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0" z="0.5"/>
        <float name="radius" value="0.5"/>
        <bsdf type="wave">
            <string name="heightfield" value="brushed"/>
            <integer name="size" value="128"/>
            <float name="uv_scale" value="2000"/>
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
</scene>
"""


@pytest.fixture(scope="module")
def envmap_scene(tmp_path_factory) -> pathlib.Path:
    folder = tmp_path_factory.mktemp("envmap")
    sky = np.ones((16, 32, 3), dtype=np.float32) * np.linspace(0.2, 1.0, 16, dtype=np.float32)[:, None, None]
    mi.set_variant("scalar_rgb")
    mi.Bitmap(sky).write(str(folder / "sky.exr"))
    path = folder / "scene.xml"
    path.write_text(ENVMAP_SCENE)
    return path


@pytest.mark.parametrize("variant", ["scalar_rgb", "scalar_spectral", "llvm_ad_rgb"])
def test_plugin_renders_beside_standard_plugins(envmap_scene, variant):
    use(variant)
    img = np.array(mi.render(mi.load_file(str(envmap_scene))), dtype=np.float64)
    assert img.shape[:2] == (16, 24)
    assert np.isfinite(img).all()
    assert img[..., :3].mean() > 0.05


def test_waveglint_renders_the_same_file(envmap_scene, waveglint_bin, tmp_path):
    out = tmp_path / "ours.exr"
    subprocess.run([str(waveglint_bin), "render", str(envmap_scene), "-o", str(out)], check=True, capture_output=True)
    use("scalar_rgb")
    assert np.isfinite(read_exr(out)).all()


def test_bsdf_values_are_the_librarys(tmp_path):
    # eval through Mitsuba's BSDF interface = f_r F cos θ from the package,
    # with F by Mitsuba's fresnel_conductor at θ_d; pdf = the kernel lobe's.
    use("scalar_rgb")
    hf = wg.Heightfield.generate("isotropic", size=64, seed=2)
    hf.save(tmp_path / "h.npy")
    bsdf = mi.load_dict({"type": "wave", "filename": str(tmp_path / "h.npy"), "uv_scale": 64.0, "material": "none"})
    si = mi.SurfaceInteraction3f()
    si.uv = mi.Point2f(0.25, 0.5)
    wo_view = np.array([-0.2, -0.1, np.sqrt(0.95)])  # towards the viewer: Mitsuba's si.wi
    wi_light = np.array([0.22, 0.08, np.sqrt(1 - 0.22**2 - 0.08**2)])
    si.wi = mi.Vector3f(*wo_view)
    ctx = mi.BSDFContext()
    value = np.array(bsdf.eval(ctx, si, mi.Vector3f(*wi_light)))
    brdf = wg.WaveBrdf(hf)
    lam = wg.spectral_wavelengths(8, "wavenumber")
    f = brdf.eval((16.0, 32.0), wi_light, wo_view, lam)
    np.testing.assert_allclose(value, wg.spectrum_to_rgb(f, lam) * wi_light[2], rtol=1e-5)
    pdf = bsdf.pdf(ctx, si, mi.Vector3f(*wi_light))
    assert pdf == pytest.approx(brdf.kernel_lobe((16.0, 32.0), wi_light, wo_view) * wi_light[2], rel=1e-5)
    # Below the horizon: nothing.
    assert np.array(bsdf.eval(ctx, si, mi.Vector3f(0.0, 0.0, -1.0))).max() == 0.0


def test_automatic_subdivision_in_the_plugin(tmp_path):
    # subdivide = "auto" plans as the package does: for the renderer's 8 bins
    # in RGB variants, from Mitsuba's 360 nm up in spectral ones.
    hf = wg.Heightfield.generate("isotropic", size=64, seed=3, correlation=4.0, rms_height=0.25)
    hf.save(tmp_path / "rough.npy")
    props = {"type": "wave", "filename": str(tmp_path / "rough.npy"), "uv_scale": 64.0,
             "material": "none", "subdivide": "auto", "accuracy": 1.0}
    use("scalar_rgb")
    bsdf = mi.load_dict(props)
    brdf = wg.WaveBrdf(hf, subdivide="auto", accuracy=1.0)
    assert brdf.subdivide > 1
    si = mi.SurfaceInteraction3f()
    si.uv = mi.Point2f(0.25, 0.5)
    wo_view = np.array([-0.2, -0.1, np.sqrt(0.95)])
    wi_light = np.array([0.22, 0.08, np.sqrt(1 - 0.22**2 - 0.08**2)])
    si.wi = mi.Vector3f(*wo_view)
    value = np.array(bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*wi_light)))
    lam = wg.spectral_wavelengths(8, "wavenumber")
    f = brdf.eval((16.0, 32.0), wi_light, wo_view, lam)
    np.testing.assert_allclose(value, wg.spectrum_to_rgb(f, lam) * wi_light[2], rtol=1e-5)
    # Fixed at the plan's count it would differ: the plan also widened the cut.
    fixed = wg.WaveBrdf(hf, subdivide=brdf.subdivide).eval((16.0, 32.0), wi_light, wo_view, lam)
    assert brdf.position_cut > 3.0 and not np.allclose(f, fixed, rtol=1e-9, atol=0)
    use("scalar_spectral")
    spectral = mi.load_dict(props)
    assert spectral.brdf.plan["shortest_wavelength"] == pytest.approx(0.36)
    assert spectral.brdf.plan["subdivide"] >= brdf.subdivide


@pytest.mark.parametrize(
    "props, words",
    [
        ({"heightfield": "isotropic", "size": 32, "colour": "red"}, 'unknown parameter "colour"'),
        ({"heightfield": "isotropic", "size": 32, "subdivide": "sometimes"}, 'must be an integer or "auto"'),
        ({"heightfield": "isotropic", "size": 32, "subdivide": 2, "accuracy": 1.0}, 'applies to subdivide = "auto" only'),
        ({"size": 32}, 'takes one heightfield'),
        ({"heightfield": "isotropic", "filename": "x.npy"}, "takes one heightfield"),
        ({"heightfield": "bumpy"}, 'unknown heightfield type "bumpy"'),
        ({"heightfield": "isotropic", "size": 32, "model": "foo"}, "unknown model"),
        ({"filename": "/no/such/surface.npy"}, "/no/such/surface.npy"),
        # These were accepted: an infinite uv_scale, a NaN or negative factor.
        ({"heightfield": "isotropic", "size": 32, "uv_scale": float("inf")}, '"uv_scale" must be a finite number'),
        ({"heightfield": "isotropic", "size": 32, "specular_reflectance": float("nan")}, "must be a finite number"),
        ({"heightfield": "isotropic", "size": 32, "specular_reflectance": -0.5}, "specular_reflectance = -0.5 is not"),
    ],
)
def test_bad_parameters_are_errors(props, words):
    use("scalar_rgb")
    with pytest.raises(Exception) as e:
        mi.load_dict({"type": "wave", **props})
    assert words in str(e.value)
