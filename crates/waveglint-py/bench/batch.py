"""The Python package's batch against the Rust API's: the same 10⁶ queries
(crates/waveglint/examples/batch_throughput.rs) through WaveBrdf.eval from
numpy arrays and through WaveBrdf::eval_batch, alternately, --runs times each;
prints each time and the median ratio. Run from the repository root after
pip install ./crates/waveglint-py:

    python3 crates/waveglint-py/bench/batch.py --runs 5
"""

import argparse
import re
import statistics
import subprocess
import time

import numpy as np

import waveglint as wg


def queries(n: int):
    i = np.arange(n, dtype=np.int64)
    centers = np.stack([(i * 7919) % 1000 + 0.5, (i * 104729) % 1000 + 0.5], axis=-1).astype(np.float64)
    wo = np.stack([-0.2 + 0.1 * ((i % 101) / 100.0 - 0.5), -0.1 + 0.1 * ((i % 37) / 36.0 - 0.5)], axis=-1)
    return centers, wo


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--queries", type=int, default=1_000_000)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "waveglint", "--example", "batch_throughput"], check=True)
    hf = wg.Heightfield.generate("isotropic", size=1024, seed=1)
    brdf = wg.WaveBrdf(hf)
    centers, wo = queries(args.queries)
    py, rs = [], []
    for _ in range(args.runs):
        start = time.perf_counter()
        f = brdf.eval(centers, (0.2, 0.1), wo, 0.5)
        py.append(time.perf_counter() - start)
        out = subprocess.run(
            ["target/release/examples/batch_throughput", str(args.queries)], check=True, capture_output=True, text=True
        ).stdout
        rs.append(float(re.search(r"in ([0-9.]+) s", out).group(1)))
        mean_rs = float(re.search(r"mean f_r ([0-9.]+)", out).group(1))
        assert abs(f.mean() - mean_rs) <= 1e-6 * mean_rs, (f.mean(), mean_rs)
        print(f"python {py[-1]:.3f} s   rust {rs[-1]:.3f} s")
    ratios = [p / r for p, r in zip(py, rs)]
    print(f"median python {statistics.median(py):.3f} s, rust {statistics.median(rs):.3f} s, "
          f"python/rust median of ratios {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
