#!/usr/bin/python3
"""Euler angles of a real flight before and after ``continuous``, as a PNG.

    PYTHONPATH=build/python /usr/bin/python3 client/python/examples/plot_continuity.py \\
        --server=127.0.0.1:50051 --output=docs/images/continuity.png

The log is the EuRoC MAV ground truth of sequence V1_02_medium (client/examples/data/
euroc_v102_gt.csv, see SOURCES.md there): a hexacopter flying indoors, Vicon-tracked, its
orientation a unit quaternion w x y z with integer-nanosecond timestamps. Its heading turns
through ±180° again and again, so its canonical yaw (``ypr:deg``, in (−180°, 180°]) jumps by
360° at each crossing. The same stream through :meth:`orient.Client.stream` with
``continuous=True`` (and resampled at 100 Hz on the way) comes out unwrapped: the heading the
vehicle actually flew. Top: canonical yaw, pitch and roll; bottom: continuous.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
from typing import Dict, Optional, Sequence

import numpy as np

import orient

DATA = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data"
LOG = DATA / "euroc_v102_gt.csv"


def load(path: pathlib.Path = LOG):
    """Returns the log's timestamps (int64 ns) and quaternions (N, 4), w x y z."""
    times = np.loadtxt(path, delimiter=",", comments="#", usecols=0, dtype=np.int64)
    q = np.loadtxt(path, delimiter=",", comments="#", usecols=(4, 5, 6, 7))
    return times, q


def angles(client: orient.Client, times, q, **options):
    """Streams the log in 0.5 s batches into ypr:deg; returns (times, angles, summary)."""
    per = 100
    batches = [orient.Batch(q[i:i + per], timestamps_ns=times[i:i + per])
               for i in range(0, len(q), per)]
    results = list(client.stream(batches, "quat", "ypr:deg", **options))
    t = np.concatenate([r.timestamps_ns for r in results if r.timestamps_ns is not None])
    return t, np.concatenate([r.values for r in results]), results[-1].summary


def run(server: str, output: Optional[str] = None) -> Dict[str, float]:
    """Converts the log both ways, draws the PNG if ``output``; returns a few numbers."""
    times, q = load()
    with orient.Client(server, timeout=60) as client:
        t0, canonical, _ = angles(client, times, q)
        t1, continuous, summary = angles(client, times, q, continuous=True, resample_hz=100,
                                         max_gap_s=0.1)
    out = {
        "samples": float(len(q)),
        "canonical_max_step_deg": float(np.abs(np.diff(canonical[:, 0])).max()),
        "continuous_max_step_deg": float(np.abs(np.diff(continuous[:, 0])).max()),
        "continuous_yaw_range_deg": float(np.ptp(continuous[:, 0])),
        "grid_rows": float(len(t1)),
    }
    if output:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
        names = ("yaw", "pitch", "roll")
        for ax, t, a, title in (
            (axes[0], t0, canonical, "canonical ypr:deg — yaw and roll jump 360° at each ±180° crossing"),
            (axes[1], t1, continuous,
             "stream(..., continuous=True, resample_hz=100) — unwrapped, on a 10 ms grid"),
        ):
            s = (t - times[0]) * 1e-9
            for i, name in enumerate(names):
                ax.plot(s, a[:, i], lw=1.1, label=name)
            ax.set_title(title, fontsize=10)
            ax.set_ylabel("degrees")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper left", fontsize=8)
        axes[0].axhline(180, color="gray", lw=0.6, ls="--")
        axes[0].axhline(-180, color="gray", lw=0.6, ls="--")
        axes[1].set_xlabel("time [s] — EuRoC MAV V1_02_medium ground truth (Burri et al. 2016)")
        fig.suptitle("Euler angles of a real flight through orientd, before and after continuous")
        fig.tight_layout()
        fig.savefig(output, dpi=110)
        plt.close(fig)
    if summary is not None:
        out["gaps"] = float(summary.gaps)
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="orientd's HOST:PORT")
    parser.add_argument("--output", default="continuity.png", help="the PNG to write")
    args = parser.parse_args(argv)
    try:
        s = run(args.server, args.output)
    except orient.OrientError as e:
        print(f"plot_continuity: {e}", file=sys.stderr)
        return 3
    print(f"{int(s['samples'])} samples: canonical yaw steps up to {s['canonical_max_step_deg']:.1f}°, "
          f"continuous up to {s['continuous_max_step_deg']:.2f}° over a yaw range of "
          f"{s['continuous_yaw_range_deg']:.0f}°; {int(s['grid_rows'])} grid rows; wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
