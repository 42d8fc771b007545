#!/usr/bin/python3
"""Decimating a real motion-capture log to 5 Hz by slerp and by mean, as a PNG.

    /usr/bin/python3 scripts/plot_resample.py                 # starts build/bin/orientd
    /usr/bin/python3 scripts/plot_resample.py --server=127.0.0.1:50051 --output=out.png

The log is 20 s of TUM-VI room1 motion capture at 120 Hz (client/examples/data/
tumvi_room1_gt_segment.csv; see SOURCES.md there): a handheld sensor rig, its orientation a unit
quaternion w x y z with integer-nanosecond timestamps. Every number is orientd's: the whole log
as continuous yaw/pitch/roll in degrees, then the same stream resampled at 5 Hz with
``resample_method="slerp"`` (each grid point interpolated at its instant: a point sample, which
aliases the hand's shake above 2.5 Hz into slow wobble) and ``"mean"`` (each grid point the
chordal mean of the 24 samples within ±100 ms: a boxcar low-pass before sampling;
docs/conventions.md §9).

The reference is the log low-passed at the 5 Hz grid's Nyquist rate, 2.5 Hz (a zero-phase
4th-order Butterworth on the continuous angles, here with scipy), at the grid times. Printed:
the RMS rotation angle between each method's grid rows and that reference (and per angle),
split into what the method does to the low-passed log itself (in-band distortion: the
mean's 200 ms boxcar flattens fast swings) and the difference the content above 2.5 Hz makes
(aliasing: a point sample keeps all of it, the mean averages most of it away).
"""

from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys
from typing import Dict, Optional, Tuple

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
LOG = REPO / "client" / "examples" / "data" / "tumvi_room1_gt_segment.csv"
HZ = 5.0
CUTOFF_HZ = HZ / 2
NAMES = ("yaw", "pitch", "roll")

try:
    import orient
except ImportError:  # run from the source tree after `make build`
    sys.path.insert(0, str(REPO / "build" / "python"))
    import orient


def load(path: pathlib.Path = LOG) -> Tuple[np.ndarray, np.ndarray]:
    """Returns the log's timestamps (int64 ns) and quaternions (N, 4), w x y z."""
    times = np.loadtxt(path, delimiter=",", comments="#", usecols=0, dtype=np.int64)
    q = np.loadtxt(path, delimiter=",", comments="#", usecols=(4, 5, 6, 7))
    return times, q


def angles(client: "orient.Client", times: np.ndarray, q: np.ndarray, **options):
    """Streams the log in 0.5 s batches into continuous ypr:deg; returns (times, angles)."""
    per = 60
    batches = [orient.Batch(q[i:i + per], timestamps_ns=times[i:i + per])
               for i in range(0, len(q), per)]
    results = list(client.stream(batches, "quat", "ypr:deg", continuous=True, **options))
    t = np.concatenate([r.timestamps_ns for r in results if r.timestamps_ns is not None])
    return t, np.concatenate([r.values for r in results])


def rotations(ypr_deg: np.ndarray):
    """ypr: R = Rz(yaw)·Ry(pitch)·Rx(roll), scipy's intrinsic "ZYX"."""
    from scipy.spatial.transform import Rotation
    return Rotation.from_euler("ZYX", ypr_deg, degrees=True)


def low_pass(times: np.ndarray, ypr: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The continuous angles low-passed at CUTOFF_HZ (zero phase), interpolated at `at`."""
    from scipy.signal import butter, sosfiltfilt
    rate = 1e9 / np.median(np.diff(times))
    sos = butter(4, CUTOFF_HZ, fs=rate, output="sos")
    smooth = sosfiltfilt(sos, ypr, axis=0)
    return np.column_stack([np.interp(at, times, smooth[:, j]) for j in range(3)])


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation angle between rows of ypr, degrees."""
    return np.degrees((rotations(a).inv() * rotations(b)).magnitude())


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def run(server: str, output: Optional[str] = None) -> Dict[str, float]:
    """Converts the log (and its low-pass) each way, draws the PNG if `output`; returns the
    numbers."""
    times, q = load()
    with orient.Client(server, timeout=30) as client:
        t0, full = angles(client, times, q)
        smooth = low_pass(t0, full, t0)
        # The low-passed log as quaternions w x y z, through the same two decimations: what
        # each method does to the motion a 5 Hz grid can carry.
        q_smooth = np.roll(rotations(smooth).as_quat(), 1, axis=1)
        out = {}
        for method in ("slerp", "mean"):
            for name, quats in (("", q), ("_smooth", q_smooth)):
                out[method + name] = angles(client, times, quats, resample_hz=HZ,
                                            resample_method=method)
    # Grid points every run output (slerp has none before the first sample).
    grid = out["slerp"][0]
    for t, _ in out.values():
        grid = np.intersect1d(grid, t)
    # Whole windows only: the mean of a window the log covers in part is off-centre.
    half = int(5e8 / HZ)
    grid = grid[(grid - half >= times[0]) & (grid + half <= times[-1])]
    pick = {k: v[1][np.isin(v[0], grid)] for k, v in out.items()}
    reference = np.column_stack([np.interp(grid, t0, smooth[:, j]) for j in range(3)])
    numbers = {"samples": float(len(times)), "grid_points": float(len(grid)),
               "rms_above_cutoff_deg": rms(angle_deg(full, smooth))}
    for method in ("slerp", "mean"):
        numbers[f"rms_{method}_deg"] = rms(angle_deg(pick[method], reference))
        # Error = in-band distortion (the method on the low-passed log) + aliased content.
        numbers[f"inband_{method}_deg"] = rms(angle_deg(pick[method + "_smooth"], reference))
        numbers[f"alias_{method}_deg"] = rms(angle_deg(pick[method], pick[method + "_smooth"]))
        for j, name in enumerate(NAMES):
            numbers[f"rms_{method}_{name}_deg"] = rms(pick[method][:, j] - reference[:, j])
    if output:
        draw(output, times[0], (t0, full), grid, pick, reference, numbers)
    return numbers


def draw(output, start, full, grid, pick, reference, numbers) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    seconds = lambda t: (t - start) * 1e-9  # noqa: E731
    fig, axes = plt.subplots(4, 1, figsize=(9, 8.4), sharex=True, dpi=80,
                             gridspec_kw={"height_ratios": [3, 3, 3, 2.2]})
    g = seconds(grid)
    for j, (ax, name) in enumerate(zip(axes, NAMES)):
        ax.plot(seconds(full[0]), full[1][:, j], color="0.55", lw=0.6,
                label="120 Hz log (continuous)")
        ax.plot(g, reference[:, j], color="k", lw=0.8, ls=":",
                label=f"log low-passed at {CUTOFF_HZ:g} Hz")
        ax.plot(g, pick["slerp"][:, j], "x", color="tab:orange", ms=4.5, mew=1.1,
                label=f"slerp, {HZ:g} Hz (RMS {numbers[f'rms_slerp_{name}_deg']:.2f}°)")
        ax.plot(g, pick["mean"][:, j], "o", color="tab:blue", ms=3.5, mfc="none", mew=1.0,
                label=f"mean, {HZ:g} Hz (RMS {numbers[f'rms_mean_{name}_deg']:.2f}°)")
        ax.set_ylabel(f"{name} (°)")
        ax.grid(alpha=0.3, lw=0.5)
        ax.legend(loc="upper right", fontsize=7, ncol=2, framealpha=0.85)
    ax = axes[-1]
    for method, style, color in (("slerp", "x-", "tab:orange"), ("mean", "o-", "tab:blue")):
        ax.plot(g, angle_deg(pick[method], reference), style, color=color, ms=3, lw=0.6,
                mfc="none", label=(
                    f"{method}: RMS {numbers[f'rms_{method}_deg']:.2f}° (in-band "
                    f"{numbers[f'inband_{method}_deg']:.2f}°, aliased "
                    f"{numbers[f'alias_{method}_deg']:.2f}°)"))
    ax.set_ylabel("angle to the\nlow-pass (°)")
    ax.set_xlabel("time (s)")
    ax.grid(alpha=0.3, lw=0.5)
    ax.legend(loc="upper right", fontsize=7, framealpha=0.85)
    fig.suptitle(
        f"TUM-VI room1 mocap, 120 Hz decimated to {HZ:g} Hz by orientd: slerp (point samples) "
        f"and mean (±{500 / HZ:g} ms windows)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.975))
    fig.savefig(output, dpi=80, metadata={"Software": None}, pil_kwargs={"optimize": True})
    plt.close(fig)


def start_orientd(binary: str) -> Tuple[subprocess.Popen, str]:
    """Starts orientd on a free loopback port; returns it and its address."""
    process = subprocess.Popen([binary, "--listen=127.0.0.1:0", "--worker_threads=2"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    assert process.stdout is not None
    line = process.stdout.readline()
    prefix = "orientd listening on "
    if not line.startswith(prefix):
        process.kill()
        raise SystemExit(f"{binary} did not print its address (got {line!r})")
    return process, line[len(prefix):].strip()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", help="orientd's address; default: start --orientd")
    parser.add_argument("--orientd", default=str(REPO / "build" / "bin" / "orientd"))
    parser.add_argument("--output", default=str(REPO / "docs" / "images" / "resample_tumvi.png"))
    args = parser.parse_args(argv)
    process = None
    server = args.server
    if not server:
        process, server = start_orientd(args.orientd)
    try:
        numbers = run(server, args.output)
    finally:
        if process is not None:
            process.terminate()
            process.wait(timeout=30)
    for key, value in numbers.items():
        print(f"{key}={value:.4g}")
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
