#!/usr/bin/python3
"""Orient's batch API against scipy's Rotation, in one run, on the same number of samples.

For each conversion of docs/performance.md it times scipy.spatial.transform.Rotation on N random
rotations (best of --repeats), then runs build/bin/orient_core_bench's BM_Orient_* benchmark
for the same conversion on a batch of N (ORIENT_BENCH_BATCH), and prints per-sample costs and
the ratio. Run with Debian's /usr/bin/python3 (python3-scipy, python3-numpy).

    bench/scipy_compare.py [--bench=build/bin/orient_core_bench] [--samples=1000000] [--json]
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

try:
    from scipy.spatial.transform import Rotation
except ImportError:  # pragma: no cover - depends on the machine
    sys.exit("scipy_compare: needs scipy (Debian: apt-get install python3-scipy)")

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_BENCH = os.path.join(HERE, "..", "build", "bin", "orient_core_bench")

def best_time(fn, repeats):
    """The shortest of `repeats` wall-clock runs of fn(), in seconds."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def scipy_cases(n, rng):
    """(name, benchmark, thunk) for each conversion; inputs are built before timing."""
    r = Rotation.random(n, random_state=rng)
    q_xyzw = r.as_quat()          # scipy's quaternions are scalar-last
    ypr = r.as_euler("ZYX")       # upper case: intrinsic, as Orient's euler:ZYX
    m = r.as_matrix()
    # ned → ros: R_ros = C_w · R_ned · C_bᵀ, with C_w (NED → ENU) a half turn about
    # (x + y)/√2 and C_b (FRD → FLU) a half turn about x.
    c_w = Rotation.from_rotvec(np.pi * np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0))
    c_b_inv = Rotation.from_rotvec([np.pi, 0.0, 0.0]).inv()
    return [
        ("quaternion → Euler ZYX", "BM_Orient_QuatToEulerZYX",
         lambda: Rotation.from_quat(q_xyzw).as_euler("ZYX")),
        ("quaternion → Euler ZXZ", "BM_Orient_QuatToEulerZXZ",
         lambda: Rotation.from_quat(q_xyzw).as_euler("ZXZ")),
        ("Euler ZYX → quaternion", "BM_Orient_EulerZYXToQuat",
         lambda: Rotation.from_euler("ZYX", ypr).as_quat()),
        ("quaternion → matrix", "BM_Orient_QuatToMatrix",
         lambda: Rotation.from_quat(q_xyzw).as_matrix()),
        ("matrix → quaternion", "BM_Orient_MatrixToQuat",
         lambda: Rotation.from_matrix(m).as_quat()),
        ("frame ned → ros (quaternions)", "BM_Orient_FrameNedToRos",
         lambda: (c_w * Rotation.from_quat(q_xyzw) * c_b_inv).as_quat()),
    ]


def orient_rates(bench, n, names, min_time):
    """items/s of each named BM_Orient_* benchmark on a batch of n, from one bench run."""
    env = dict(os.environ, ORIENT_BENCH_BATCH=str(n))
    pattern = "^(" + "|".join(names) + ")$"
    out = subprocess.run(
        [bench, f"--benchmark_filter={pattern}", f"--benchmark_min_time={min_time}",
         "--benchmark_format=json"],
        env=env, check=True, capture_output=True, text=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        rates[b["name"]] = b["items_per_second"]
    missing = [name for name in names if name not in rates]
    if missing:
        sys.exit(f"scipy_compare: {bench} did not report {', '.join(missing)}")
    return rates


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", default=DEFAULT_BENCH, help="path of orient_core_bench")
    parser.add_argument("--samples", type=int, default=1_000_000, help="samples per batch")
    parser.add_argument("--repeats", type=int, default=3, help="scipy runs; the best counts")
    parser.add_argument("--min_time", type=float, default=0.5,
                        help="Google Benchmark's --benchmark_min_time for Orient")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    args = parser.parse_args()
    if args.samples < 1 or args.repeats < 1:
        parser.error("--samples and --repeats must be at least 1")
    if not os.access(args.bench, os.X_OK):
        sys.exit(f"scipy_compare: {args.bench} is not an executable (run `make build`)")

    rng = np.random.default_rng(42)
    cases = scipy_cases(args.samples, rng)
    scipy_ns = {}
    for name, bench_name, thunk in cases:
        scipy_ns[bench_name] = best_time(thunk, args.repeats) / args.samples * 1e9
        if not args.json:
            print(f"scipy {name}: {scipy_ns[bench_name]:.1f} ns/sample", file=sys.stderr)
    rates = orient_rates(args.bench, args.samples, [c[1] for c in cases], args.min_time)

    if not args.json:
        print(f"{args.samples} samples per batch, scipy best of {args.repeats}")
        print(f"{'conversion':32} {'scipy ns':>10} {'Orient ns':>10} {'ratio':>8}")
    for name, bench_name, _ in cases:
        orient_ns = 1e9 / rates[bench_name]
        ratio = scipy_ns[bench_name] / orient_ns
        if args.json:
            print(json.dumps({"conversion": name, "benchmark": bench_name,
                              "samples": args.samples, "scipy_ns_per_sample": scipy_ns[bench_name],
                              "orient_ns_per_sample": orient_ns, "ratio": ratio}))
        else:
            print(f"{name:32} {scipy_ns[bench_name]:10.1f} {orient_ns:10.2f} {ratio:7.0f}×")


if __name__ == "__main__":
    main()
