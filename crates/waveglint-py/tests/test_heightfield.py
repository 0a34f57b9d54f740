"""waveglint.Heightfield: construction, the no-copy view, files, statistics,
and errors."""

import subprocess

import numpy as np
import pytest

import waveglint as wg


def test_generate_matches_the_command_line(tmp_path, waveglint_bin):
    # The same generator, parameters and seed through the CLI's file.
    out = tmp_path / "b.npy"
    subprocess.run(
        [str(waveglint_bin), "heightfield", "generate", "brushed", "--size", "64", "--seed", "3",
         "--rms-height", "0.2", "--direction", "0", "--out", str(out)],
        check=True, capture_output=True,
    )
    cli = np.load(out)
    hf = wg.Heightfield.generate("brushed", size=64, seed=3, rms_height=0.2, direction=0)
    assert hf.shape == (64, 64)
    np.testing.assert_array_equal(hf.heights, cli)
    # Another seed is another surface.
    other = wg.Heightfield.generate("brushed", size=64, seed=4, rms_height=0.2, direction=0)
    assert not np.array_equal(other.heights, cli)


def test_heights_are_a_read_only_view_without_copy():
    hf = wg.Heightfield(np.arange(12.0).reshape(3, 4), texel=0.5)
    a, b = hf.heights, hf.heights
    assert a.dtype == np.float32 and a.shape == (3, 4) and hf.texel == 0.5
    assert np.shares_memory(a, b)  # both views of the heightfield's own memory
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    np.testing.assert_array_equal(a, np.arange(12.0).reshape(3, 4))
    # The view keeps the heightfield alive.
    del hf
    assert a[2, 3] == 11.0


def test_save_and_load_round_trip(tmp_path):
    hf = wg.Heightfield.generate("isotropic", size=32, seed=2)
    for name in ("h.npy", "h.exr"):
        hf.save(tmp_path / name)
        back = wg.Heightfield.load(tmp_path / name)
        np.testing.assert_array_equal(back.heights, hf.heights)
        assert back.texel == hf.texel
    assert wg.Heightfield.load(tmp_path / "h.npy", texel=2.0).texel == 2.0


def test_png_save_takes_a_vertical_scale(tmp_path):
    # The error used to point to a save_png16 that Python lacks.
    hf = wg.Heightfield.generate("isotropic", size=32, seed=2)
    with pytest.raises(ValueError, match=r"a PNG needs vertical_scale="):
        hf.save(tmp_path / "h.png")
    with pytest.raises(ValueError, match="vertical_scale applies to a .png only"):
        hf.save(tmp_path / "h.npy", vertical_scale=1e-4)
    assert not list(tmp_path.iterdir())
    hf.save(tmp_path / "h.png", vertical_scale=1e-4)
    back = wg.Heightfield.load(tmp_path / "h.png", vertical_scale=1e-4).heights
    # The PNG keeps heights less their minimum, to half a unit.
    offset = hf.heights.min()
    np.testing.assert_allclose(back + offset, hf.heights, atol=0.6e-4)


def test_info_agrees_with_numpy():
    rng = np.random.default_rng(5)
    h = rng.normal(0.0, 0.3, (48, 40))
    info = wg.Heightfield(h, texel=1.0).info()
    h32 = h.astype(np.float32).astype(np.float64)
    assert (info["width"], info["height"]) == (40, 48)
    assert info["min"] == pytest.approx(h32.min(), rel=1e-6)
    assert info["max"] == pytest.approx(h32.max(), rel=1e-6)
    assert info["mean"] == pytest.approx(h32.mean(), abs=1e-9)
    assert info["rms_height"] == pytest.approx(h32.std(), rel=1e-6)
    # Periodic central differences along x (columns), in µm per µm.
    sx = (np.roll(h32, -1, axis=1) - np.roll(h32, 1, axis=1)) / 2.0
    assert info["rms_slope"][0] == pytest.approx(np.sqrt((sx * sx).mean()), rel=1e-6)
    assert "rms height" in str(wg.Heightfield(h))


def test_generators_and_their_parameters():
    assert set(wg.GENERATORS) == {"isotropic", "brushed", "scratched", "flat"}
    assert "correlation" in wg.generator_parameters("isotropic")
    flat = wg.Heightfield.generate("flat", size=8)
    assert not flat.heights.any()


@pytest.mark.parametrize(
    "make, error, words",
    [
        (lambda: wg.Heightfield(np.zeros((2, 2, 2))), ValueError, "2-D array"),
        (lambda: wg.Heightfield(np.array([["a", "b"]])), ValueError, "real numbers"),
        (lambda: wg.Heightfield(np.array([[np.nan, 0.0], [0.0, 0.0]])), ValueError, "NaN"),
        (lambda: wg.Heightfield(np.zeros((4, 4)), texel=-1.0), ValueError, "texel"),
        (lambda: wg.Heightfield.load("/no/such/file.exr"), FileNotFoundError, "/no/such/file.exr"),
        (lambda: wg.Heightfield.generate("bumpy"), ValueError, 'unknown heightfield type "bumpy"'),
        (lambda: wg.Heightfield.generate("isotropic", depth=1), ValueError, 'unknown parameter "depth"'),
        (lambda: wg.Heightfield.generate("isotropic", size=100000), ValueError, "out of range"),
        (lambda: wg.Heightfield.generate("isotropic", size=2.5), ValueError, "size"),
    ],
)
def test_bad_input_raises_a_clear_error(make, error, words):
    with pytest.raises(error, match=None) as e:
        make()
    assert words in str(e.value)


def test_unwritable_path_is_an_os_error(tmp_path):
    hf = wg.Heightfield.generate("flat", size=8)
    with pytest.raises(OSError):
        hf.save(tmp_path / "missing-dir" / "h.npy")
