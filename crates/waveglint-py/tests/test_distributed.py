"""waveglint.distributed on a real Dask cluster (two worker processes on
loopback): the frame equals the single-process render bit for bit, even when
a worker is killed in the middle; workers load the scene once; bad input
fails before any task is sent."""

import os
import signal
import subprocess

import numpy as np
import pytest

from conftest import missing

try:
    from dask.distributed import Client, LocalCluster
except ImportError:  # pragma: no cover
    Client = None

import waveglint.distributed as wd

SIZE = {"width": "96", "height": "54", "hf_size": "1024"}


@pytest.fixture(scope="module")
def client():
    if Client is None:
        missing("dask.distributed")
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def exr_pixels(path):
    """Every channel of an EXR, read by Mitsuba's reader (not waveglint's)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(str(path)))


@pytest.fixture(scope="module")
def single(repo, waveglint_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("single") / "frame.exr"
    defines = [a for k, v in SIZE.items() for a in ("-D", f"{k}={v}")]
    subprocess.run(
        [str(waveglint_bin), "render", str(repo / "scenes" / "patch_isotropic.xml"), *defines, "--spp", "8", "-o", str(out)],
        check=True, capture_output=True,
    )
    return exr_pixels(out)


def test_tiles_on_dask_equal_the_single_render(client, repo, single, tmp_path):
    out = tmp_path / "frame.exr"
    info = wd.render(repo / "scenes" / "patch_isotropic.xml", client, tiles=6, out=out, defines=SIZE, spp=8, progress=False)
    frame = exr_pixels(out)
    assert frame.shape == single.shape == (54, 96, 12)  # the frame and its three component layers
    assert np.array_equal(frame, single)
    assert info["parts"] == 6
    # Each worker process loaded the scene once for all of its tiles.
    assert sum(info["workers"].values()) == 6
    assert all(n == 1 for n in info["loads"].values())


def test_a_killed_worker_does_not_change_the_frame(client, repo, single, tmp_path):
    out = tmp_path / "frame.exr"
    killed = []

    def kill_one(done, total):
        if not killed:
            pids = sorted(client.run(os.getpid).values())
            os.kill(pids[-1], signal.SIGKILL)
            killed.append(pids[-1])

    info = wd.render(
        repo / "scenes" / "patch_isotropic.xml", client, tiles=12, out=out, defines=SIZE, spp=8,
        progress=False, on_part=kill_one,
    )
    assert killed
    # Killed after the first part arrived: every later part, and any result
    # it held but had not sent, came from another process.
    assert sum(n for pid, n in info["workers"].items() if pid != killed[0]) >= 11
    assert np.array_equal(exr_pixels(out), single)


def test_frames_of_an_animation_equal_waveglint_animate(client, repo, waveglint_bin, tmp_path):
    scene = repo / "scenes" / "patch_isotropic.xml"
    small = {"width": "48", "height": "27", "hf_size": "1024"}
    cli = tmp_path / "cli"
    defines = [a for k, v in small.items() for a in ("-D", f"{k}={v}")]
    subprocess.run(
        [str(waveglint_bin), "animate", str(scene), "--vary", "intensity=0.001:0.004", "--frames", "3",
         "--out", str(cli), *defines],
        check=True, capture_output=True,
    )
    ours = tmp_path / "dask"
    info = wd.render(scene, client, tiles=3, out=ours, defines=small, frames=3, vary="intensity=0.001:0.004",
                     png=True, progress=False)
    assert info["parts"] == 9
    for k in range(3):
        assert np.array_equal(exr_pixels(ours / f"frame_{k:04}.exr"), exr_pixels(cli / f"frame_{k:04}.exr"))
        assert (ours / f"frame_{k:04}.png").exists()
    # The light brightens from frame to frame.
    assert exr_pixels(ours / "frame_0000.exr").sum() < exr_pixels(ours / "frame_0002.exr").sum()


def test_bad_input_fails_before_any_task(client, repo, tmp_path):
    scene = repo / "scenes" / "patch_isotropic.xml"
    with pytest.raises(ValueError, match="bands of rows"):
        wd.render(scene, client, tiles=0, out=tmp_path / "a.exr", defines=SIZE)
    with pytest.raises(ValueError, match="bands of rows"):
        wd.render(scene, client, tiles=55, out=tmp_path / "a.exr", defines=SIZE)
    with pytest.raises(ValueError, match="cannot be written"):
        wd.render(scene, client, tiles=2, out=tmp_path / "no" / "such" / "dir" / "a.exr", defines=SIZE)
    # Files named for another format (an EXR was written as a.txt).
    with pytest.raises(ValueError, match=r"a.txt: expected a file name ending in .exr"):
        wd.render(scene, client, tiles=2, out=tmp_path / "a.txt", defines=SIZE)
    with pytest.raises(ValueError, match=r"a.jpg: expected a file name ending in .png"):
        wd.render(scene, client, tiles=2, out=tmp_path / "a.exr", png=tmp_path / "a.jpg", defines=SIZE)
    with pytest.raises(ValueError, match="widht"):
        wd.render(scene, client, tiles=2, out=tmp_path / "a.exr", defines={"widht": "8"})
    with pytest.raises(FileNotFoundError):
        wd.render(tmp_path / "missing.xml", client, tiles=2, out=tmp_path / "a.exr")
    with pytest.raises(ValueError, match="outside the visible range"):
        wd.render(scene, client, tiles=2, out=tmp_path / "a.exr", defines=SIZE, wavelength=2.0)
    with pytest.raises(ValueError, match="unknown render setting 'sp'"):
        wd.render(scene, client, tiles=2, out=tmp_path / "a.exr", defines=SIZE, sp=4)
    with pytest.raises(ValueError, match="expected NAME=FROM:TO"):
        wd.render(scene, client, tiles=2, out=tmp_path / "anim", defines=SIZE, frames=2, vary="intensity")
    with pytest.raises(ValueError, match="both frames= and vary="):
        wd.render(scene, client, tiles=2, out=tmp_path / "anim", defines=SIZE, frames=2)
    with pytest.raises(ValueError, match="bands of rows"):
        wd.render(scene, client, tiles=0, out=tmp_path / "anim", defines=SIZE, frames=2, vary="intensity=0:1")
    # A frame count past the command line's limit (2**32 - 1 aborted on a
    # 100 GB allocation).
    for frames in [10_001, 2**32 - 1]:
        with pytest.raises(ValueError, match="1 to 10000 frames"):
            wd.render(scene, client, tiles=2, out=tmp_path / "anim", defines=SIZE, frames=frames,
                      vary="intensity=0:1")
    assert not (tmp_path / "anim").exists()
    assert not (tmp_path / "a.exr").exists() and not (tmp_path / "a.txt").exists()
