"""The cost of distribution: the Patch frame on a Dask LocalCluster of 1 and
2 single-threaded workers (RAYON_NUM_THREADS=1) at several tile counts,
against `waveglint render` on all cores and on one thread. Run from the
repository root after `cargo build --release` and
`pip install './crates/waveglint-py[distributed]'`:

    python3 crates/waveglint-py/bench/dask_scaling.py --runs 3
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

from dask.distributed import Client, LocalCluster

import waveglint.distributed as wd

SCENE = "scenes/patch_isotropic.xml"


def plain(size, threads, runs):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    times = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as d:
            start = time.perf_counter()
            subprocess.run(
                ["target/release/waveglint", "render", SCENE, "-D", f"width={size[0]}", "-D", f"height={size[1]}",
                 "-o", f"{d}/f.exr"], check=True, capture_output=True, env=env)
            times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--width", type=int, default=160)
    ap.add_argument("--height", type=int, default=90)
    args = ap.parse_args()
    size = (args.width, args.height)
    defines = {"width": str(size[0]), "height": str(size[1])}
    print(f"Patch {size[0]}×{size[1]}, 4 spp; medians of {args.runs} runs")
    print(f"waveglint render, all cores: {plain(size, None, args.runs):.2f} s")
    one = plain(size, 1, args.runs)
    print(f"waveglint render, 1 thread:  {one:.2f} s")
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, env={"RAYON_NUM_THREADS": "1"})
        client = Client(cluster)
        with tempfile.TemporaryDirectory() as d:
            # A first render loads the scene on every worker.
            start = time.perf_counter()
            wd.render(SCENE, client, tiles=2 * workers, out=f"{d}/f.exr", defines=defines, progress=False)
            print(f"{workers} worker(s): first render (scene loads) {time.perf_counter() - start:.2f} s")
            for tiles in (1, 2, 4, 8, 16, 45, 90):
                if tiles < workers:
                    continue
                times = []
                for _ in range(args.runs):
                    start = time.perf_counter()
                    wd.render(SCENE, client, tiles=tiles, out=f"{d}/f.exr", defines=defines, progress=False)
                    times.append(time.perf_counter() - start)
                t = statistics.median(times)
                ideal = one / workers
                print(f"{workers} worker(s), {tiles:3d} tiles ({size[1] // tiles} rows): {t:.2f} s, "
                      f"{(t - ideal) / tiles * 1000:.1f} ms a tile over {ideal:.2f} s")
        client.close()
        cluster.close()


if __name__ == "__main__":
    main()
