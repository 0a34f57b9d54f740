"""waveglint.WaveBrdf and GeometricBrdf: values against the command line
and the brute-force oracle, the batch's broadcasting, the lobe's layout,
colour, and errors."""

import subprocess
import threading
import time

import numpy as np
import pytest

import waveglint as wg


@pytest.fixture(scope="module")
def hf():
    return wg.Heightfield.generate("isotropic", size=96, seed=4)


@pytest.fixture(scope="module")
def brdf(hf):
    return wg.WaveBrdf(hf)


def test_values_match_the_command_line(tmp_path, hf, waveglint_bin):
    # The CLI reads the same surface from a file and evaluates it its own way.
    path = tmp_path / "h.npy"
    hf.save(path)
    for model in ("rohs", "ghs"):
        out = subprocess.run(
            [str(waveglint_bin), "eval", "--heightfield", str(path), "--incident", "0.2,0.1",
             "--outgoing", "-0.25,-0.05", "--center", "30,20", "--model", model, "--wavelength", "0.6"],
            check=True, capture_output=True, text=True,
        ).stdout
        cli = float(out.split()[-1])
        ours = wg.WaveBrdf(hf, model=model).eval((30.0, 20.0), (0.2, 0.1), (-0.25, -0.05), 0.6)
        assert ours.shape == ()
        assert ours == pytest.approx(cli, rel=1e-9)


def test_pruned_batch_matches_brute_force(brdf):
    rng = np.random.default_rng(1)
    centers = rng.uniform(0, 96, (40, 2))
    wi = rng.uniform(-0.4, 0.4, (40, 2))
    wo = -wi + rng.normal(0, 0.03, (40, 2))
    lam = np.array([0.4, 0.5, 0.7])
    fast = brdf.eval(centers, wi, wo, lam)
    slow = brdf.eval(centers, wi, wo, lam, optics="brute")
    assert fast.shape == (40, 3)
    assert (fast > 0).all()
    assert np.abs(fast - slow).max() <= 2e-3 * slow.max()


def test_batches_broadcast_and_accept_xy_or_vectors(brdf):
    centers = np.stack(np.meshgrid(np.linspace(10, 80, 5), np.linspace(10, 80, 4)), axis=-1)  # (4, 5, 2)
    f = brdf.eval(centers, (0.2, 0.1), (-0.2, -0.1), [0.45, 0.55])
    assert f.shape == (4, 5, 2)
    one = brdf.eval(centers[2, 3], (0.2, 0.1), (-0.2, -0.1), [0.45, 0.55])
    np.testing.assert_array_equal(f[2, 3], one)
    # (x, y) and the unit vector (x, y, z), unnormalised vectors too.
    z = np.sqrt(1 - 0.2**2 - 0.1**2)
    g = brdf.eval(centers, 3.0 * np.array([0.2, 0.1, z]), (-0.2, -0.1), [0.45, 0.55])
    np.testing.assert_allclose(g, f, rtol=1e-12)
    assert brdf.eval(np.zeros((0, 2)), (0.2, 0.1), (0, 0), [0.5]).shape == (0, 1)


def test_lobe_rows_are_y_and_columns_are_x(brdf):
    n = 16
    lobe = brdf.lobe((0.2, 0.1), center=(40.0, 50.0), resolution=n, optics="wave")
    assert lobe.shape == (n, n)
    t = (np.arange(n) + 0.5) * 2.0 / n - 1.0
    for r, c in [(5, 6), (7, 3), (9, 12)]:
        f = brdf.eval((40.0, 50.0), (0.2, 0.1), (t[c], t[r]), 0.5)
        assert lobe[r, c] == pytest.approx(f, rel=1e-12)
    assert lobe[0, 0] == 0.0  # outside the unit disc


def test_spectral_lobe_is_the_colour_of_its_wavelengths(brdf):
    n = 12
    rgb = brdf.lobe((0.1, 0.0), resolution=n, spectral=4, optics="wave")
    assert rgb.shape == (n, n, 3)
    lam = wg.spectral_wavelengths(4)
    per = np.stack([brdf.lobe((0.1, 0.0), resolution=n, wavelength=l, optics="wave") for l in lam], axis=-1)
    want = wg.spectrum_to_rgb(per, lam)
    # The bins' wavenumbers are in progression, so the spectral lobe steps
    # by recurrences in f32: equal to the separate lobes to f32 rounding
    # (measured 5e-7 of the peak); other bins would differ by far more.
    np.testing.assert_allclose(rgb, want, rtol=0, atol=1e-5 * np.abs(want).max())


def test_eval_releases_the_gil(hf):
    brdf = wg.WaveBrdf(hf)
    centers = np.random.default_rng(2).uniform(0, 96, (20000, 2))
    ticks = []
    worker = threading.Thread(target=lambda: brdf.eval(centers, (0.2, 0.1), (-0.2, -0.1), [0.5, 0.6], optics="brute"))
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    assert len(ticks) > 10  # the main thread ran while the batch did


def test_kernel_sampling_draws_from_its_density(brdf):
    # A histogram of ω_i.xy drawn for ω_o against the density's integral over
    # each bin (p(ψ̄) is per unit of ω_i.xy, so per solid angle p cos θ_i).
    rng = np.random.default_rng(3)
    wi = brdf.sample_kernels((48.0, 48.0), (-0.2, -0.1), rng.uniform(0, 1, (40000, 4)))
    assert (wi[:, 2] > 0).mean() > 0.99
    bins, sub, lo, hi = 8, 8, np.array([-0.1, -0.2]), np.array([0.5, 0.4])
    counts, _, _ = np.histogram2d(wi[:, 0], wi[:, 1], bins=bins, range=[[lo[0], hi[0]], [lo[1], hi[1]]])
    # Midpoint rule on sub × sub points a bin.
    fine = sub * bins
    x = lo[0] + (np.arange(fine) + 0.5) * (hi[0] - lo[0]) / fine
    y = lo[1] + (np.arange(fine) + 0.5) * (hi[1] - lo[1]) / fine
    xy = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    p = brdf.kernel_lobe((48.0, 48.0), xy, (-0.2, -0.1))
    expected = p.reshape(bins, sub, bins, sub).sum(axis=(1, 3)) * ((hi - lo).prod() / fine**2)
    assert counts.sum() / len(wi) == pytest.approx(expected.sum(), abs=0.02)
    # The two distributions within the window: total variation distance
    # (0.014–0.016 measured for two seeds, about the noise of 40000 draws).
    tv = 0.5 * np.abs(counts / counts.sum() - expected / expected.sum()).sum()
    assert tv < 0.03


def test_geometric_brdf(hf):
    g = wg.GeometricBrdf(hf)
    lobe = g.lobe((0.2, 0.1), resolution=32)
    assert lobe.shape == (32, 32)
    t = (np.arange(32) + 0.5) / 16 - 1
    assert lobe[13, 9] == pytest.approx(g.eval((48.0, 48.0), (0.2, 0.1), (t[9], t[13])), rel=1e-12)
    # The geometric lobe of a smooth surface sits around the mirror direction.
    r, c = np.unravel_index(np.argmax(lobe), lobe.shape)
    assert abs(t[c] + 0.2) < 0.1 and abs(t[r] + 0.1) < 0.1


def test_spectrum_to_rgb():
    lam = wg.spectral_wavelengths(8, "wavenumber")
    np.testing.assert_allclose(wg.spectrum_to_rgb(np.full((2, 3, 8), 0.25), lam), 0.25, rtol=1e-12)
    with pytest.raises(ValueError, match="spectral_wavelengths"):
        wg.spectrum_to_rgb(np.ones(3), [0.4, 0.5, 0.6])
    with pytest.raises(ValueError, match="shape"):
        wg.spectrum_to_rgb(np.ones(4), lam)


def test_conductor_ior():
    ior = wg.conductor_ior("Al", [0.5, 0.6])
    assert ior.shape == (2,) and ior.dtype == np.complex128
    n, k = ior[0].real, ior[0].imag
    r0 = ((n - 1) ** 2 + k**2) / ((n + 1) ** 2 + k**2)
    assert 0.90 < r0 < 0.93  # aluminium reflects about 92% of green light
    with pytest.raises(ValueError, match="unknown"):
        wg.conductor_ior("Unobtainium", [0.5])


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda b: b.eval((np.nan, 1.0), (0.2, 0.1), (0, 0)), "finite"),
        (lambda b: b.eval((1.0, 1.0), (0.2, np.nan), (0, 0)), "finite"),
        (lambda b: b.eval((1.0, 1.0), (0.9, 0.9), (0, 0)), "outside the unit disc"),
        (lambda b: b.eval((1.0, 1.0), (0.2, 0.1, -0.5), (0, 0)), "above the surface"),
        (lambda b: b.eval((1.0, 1.0, 1.0), (0.2, 0.1), (0, 0)), "shape (..., 2)"),
        (lambda b: b.eval(np.zeros((3, 2)), np.zeros((4, 2)), (0, 0)), "do not broadcast"),
        # An outer product by mistake: 10⁸ queries, refused before numpy copies them.
        (lambda b: b.eval(np.zeros((10**4, 1, 2)), np.zeros((10**4, 2)), (0, 0)), "broadcast to (10000, 10000)"),
        (lambda b: b.sample_kernels(np.zeros((10**4, 1, 2)), (0, 0), np.zeros((10**4, 4))), "more than the 67108864"),
        (lambda b: b.eval((1.0, 1.0), (0.2, 0.1), (0, 0), -0.5), "wavelength"),
        (lambda b: b.eval((1.0, 1.0), (0.2, 0.1), (0, 0), optics="magic"), "unknown optics"),
        (lambda b: b.lobe((0.2, 0.1), resolution=0), "resolution"),
        (lambda b: b.lobe((0.2,), resolution=8), "pair"),
        # The kernels' lobe gave 0 and drew nothing at a wavelength of 0, -1 or NaN.
        (lambda b: b.kernel_lobe((1.0, 1.0), (0.2, 0.1), (0, 0), 0.0), "wavelength 0 µm is not a positive number"),
        (lambda b: b.kernel_lobe((1.0, 1.0), (0.2, 0.1), (0, 0), np.nan), "not a positive number"),
        (lambda b: b.sample_kernels((1.0, 1.0), (0, 0), (0.5,) * 4, -1.0), "wavelength -1 µm"),
        (lambda b: b.sample_kernels((1.0, 1.0), (0, 0), (0.5, 0.5, 0.5, 1.0)), "u must lie in [0, 1), not 1"),
    ],
)
def test_bad_queries_raise_value_errors(brdf, call, words):
    with pytest.raises(ValueError) as e:
        call(brdf)
    assert words in str(e.value)


def test_bad_settings_raise_value_errors(hf):
    with pytest.raises(ValueError, match="unknown model 'foo'"):
        wg.WaveBrdf(hf, model="foo")
    with pytest.raises(ValueError, match="coherence"):
        wg.WaveBrdf(hf, coherence=-1.0)
    # Fixed counts reach what subdivide="auto" may choose, as in the CLI.
    assert wg.WaveBrdf(hf, subdivide=16).subdivide == 16
    with pytest.raises(ValueError, match="subdivide = 17 is not within 1 to 16"):
        wg.WaveBrdf(hf, subdivide=17)
    with pytest.raises(TypeError):
        wg.WaveBrdf(np.zeros((4, 4)))


def test_automatic_subdivision_is_the_command_lines_plan(tmp_path, waveglint_bin):
    # A rough surface (correlation 4 µm), where 1% needs more than one
    # linear kernel a texel; the CLI plans the same from a file, its own way.
    hf = wg.Heightfield.generate("isotropic", size=64, seed=3, correlation=4.0, rms_height=0.25)
    path = tmp_path / "rough.npy"
    hf.save(path)
    for accuracy in (1.0, 3.0):
        out = subprocess.run(
            [str(waveglint_bin), "eval", "--heightfield", str(path), "--incident", "0.2,0.1",
             "--outgoing", "-0.25,-0.05", "--center", "30,20", "--wavelength", "0.6",
             "--subdivide", "auto", "--accuracy", str(accuracy)],
            check=True, capture_output=True, text=True,
        )
        line = next(l for l in out.stderr.splitlines() if l.startswith("--subdivide auto: "))
        n = int(line[len("--subdivide auto: "):].split("×")[0])
        cut = float(line.split("position cut ")[1].split("σ")[0])
        brdf = wg.WaveBrdf(hf, subdivide="auto", accuracy=accuracy, shortest_wavelength=0.6)
        plan = brdf.plan
        assert (brdf.subdivide, plan["subdivide"], brdf.position_cut, plan["position_cut"]) == (n, n, cut, cut), line
        assert plan["shortest_wavelength"] == 0.6
        assert plan["predicted"] <= accuracy / 100, plan
        f = brdf.eval((30.0, 20.0), (0.2, 0.1), (-0.25, -0.05), 0.6)
        assert f == pytest.approx(float(out.stdout.split()[-1]), rel=1e-9), line
    assert wg.WaveBrdf(hf, subdivide="auto").subdivide > 1
    # A fixed count has no plan and keeps the paper's cut.
    fixed = wg.WaveBrdf(hf, subdivide=2)
    assert fixed.plan is None and fixed.position_cut == 3.0
    # By default it plans for the shortest of the renderer's 8 bins.
    shortest = float(np.min(wg.spectral_wavelengths(8, "wavenumber")))
    assert wg.WaveBrdf(hf, subdivide="auto").plan["shortest_wavelength"] == shortest


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"subdivide": "many"}, 'whole number or "auto"'),
        ({"subdivide": 2, "accuracy": 1.0}, 'applies to subdivide = "auto" only'),
        ({"subdivide": 2, "shortest_wavelength": 0.4}, 'applies to subdivide = "auto" only'),
        ({"subdivide": "auto", "accuracy": 0.1}, "is not an accuracy from 0.5% to 50%"),
        ({"subdivide": "auto", "shortest_wavelength": -0.4}, "is not a positive number"),
    ],
)
def test_bad_automatic_subdivision_raises_value_errors(hf, kwargs, words):
    with pytest.raises(ValueError) as e:
        wg.WaveBrdf(hf, **kwargs)
    assert words in str(e.value)
