#!/usr/bin/python3
"""A game-engine stream in Unity's convention, fed through orientd into ROS poses.

    PYTHONPATH=build/python /usr/bin/python3 client/python/examples/game_stream.py \\
        --server=127.0.0.1:50051 --output=game_stream.png

The stream is a VR head-tracking path at 72 Hz (a headset's display rate), generated here with
a fixed seed: the player walks about the room (the head's position, with a bob), looks around
(yaw sweeps and glances), nods (pitch) and tilts the head (roll). Its angles are Unity's own:
``transform.eulerAngles`` in degrees, applied Z, then X, then Y about Unity's left-handed axes
(x right/east, y up, z forward/north) — the spec ``euler:YXZ:deg@unity`` (intrinsic Y-X-Z:
yaw, pitch, roll) — and its position ``transform.position`` in metres on the same axes.

1. The server turns those angles into the quaternions a Unity scene publishes
   (``transform.rotation``, x y z w): spec ``quat:xyzw@unity``.
2. The game stream is the transform, rotation and position as one record
   (docs/conventions.md §8): ``quat:xyzw+head=vec:world@unity``. It goes through
   :meth:`orient.Client.stream` in batches of 100 ms, each with its timestamps and its two
   items given by name, into a ROS pose (``quat:xyzw+head=vec:world@ros``: ENU/FLU, x y z w
   as in geometry_msgs/Pose), as a Unity-to-ROS bridge would; the results are read back by
   item, ``result.items["orientation"]`` and ``result.items["head"]``.
3. For the plot, the ROS quaternions become ROS roll/pitch/yaw (``rpy:deg@ros``), and the
   angles before (Unity) and after (ROS) are drawn one above the other in a PNG, over the ROS
   position.

The summary checks what the two conventions imply (every number comes from the server):
yaw_ros = 90° − yaw_unity (Unity's yaw turns clockwise from north, ROS's counter-clockwise from
east), pitch_ros = pitch_unity (both nose-down positive), roll_ros = −roll_unity, and the
position (x, y, z)_ros = (x, z, y)_unity (east, north, up): a position is polar, so the
left-handed world's axis change applies to it as it is.
"""

from __future__ import annotations

import argparse
import sys
from typing import Dict, Iterator, List, Optional, Sequence

import grpc
import numpy as np

import orient

UNITY_ANGLES = "euler:YXZ:deg@unity"  # transform.eulerAngles: yaw (Y), pitch (X), roll (Z)
UNITY_QUAT = "quat:xyzw@unity"  # transform.rotation
UNITY_POSE = "quat:xyzw+head=vec:world@unity"  # transform.rotation, transform.position
ROS_POSE = "quat:xyzw+head=vec:world@ros"  # geometry_msgs/Pose in ENU/FLU
ROS_QUAT = "quat:xyzw@ros"  # geometry_msgs/Quaternion in ENU/FLU
ROS_RPY = "rpy:deg@ros"


def head_tracking_path(rate_hz: float, duration_s: float, seed: int) -> Dict[str, np.ndarray]:
    """Returns a seeded head-tracking path: time (ns), Unity yaw, pitch, roll (degrees) and
    Unity head position (metres, x east, y up, z north)."""
    rng = np.random.default_rng(seed)
    n = max(2, int(round(rate_hz * duration_s)))
    t = np.arange(n) / rate_hz
    # Look around: a slow sweep, quick glances (smoothed steps every ~2 s), and tremor.
    hold = max(1, int(rate_hz * 2.0))
    targets = rng.uniform(-25.0, 25.0, n // hold + 1)
    steps = np.repeat(targets, hold)[:n]
    window = max(1, int(rate_hz * 0.3))
    padded = np.pad(steps, (window, window), mode="edge")
    glances = np.convolve(padded, np.ones(window) / window, mode="same")[window:-window]
    yaw = 55.0 * np.sin(2 * np.pi * 0.05 * t) + glances + rng.normal(0.0, 0.2, n)
    pitch = 15.0 * np.sin(2 * np.pi * 0.23 * t + 0.5) + rng.normal(0.0, 0.2, n)
    roll = 8.0 * np.sin(2 * np.pi * 0.31 * t + 1.0) + rng.normal(0.0, 0.2, n)
    # Walking a loop of the room at eye height 1.7 m, the head bobbing at the step rate.
    east = 1.5 * np.sin(2 * np.pi * 0.04 * t) + rng.normal(0.0, 0.002, n)
    north = 1.0 * np.sin(2 * np.pi * 0.08 * t) + rng.normal(0.0, 0.002, n)
    up = 1.7 + 0.02 * np.sin(2 * np.pi * 1.8 * t)
    # Unity reports eulerAngles in [0, 360).
    return {
        "t_ns": (t * 1e9).astype(np.int64),
        "unity": np.column_stack([np.mod(yaw, 360.0), pitch, roll]),
        "position": np.column_stack([east, up, north]),
    }


def batches(
    quats: np.ndarray, positions: np.ndarray, t_ns: np.ndarray, batch_samples: int
) -> Iterator[orient.Batch]:
    """Yields the game stream in batches, each with its timestamps, as a live source would:
    the record's items by name, which the client lays out as UNITY_POSE orders them."""
    for start in range(0, quats.shape[0], batch_samples):
        stop = start + batch_samples
        items = {"orientation": quats[start:stop], "head": positions[start:stop]}
        yield orient.Batch(items, timestamps_ns=t_ns[start:stop])


def wrap180(a: np.ndarray) -> np.ndarray:
    """Angles wrapped into (-180, 180]."""
    w = np.mod(a + 180.0, 360.0) - 180.0
    return np.where(w == -180.0, 180.0, w)


def _gaps_at_wraps(a: np.ndarray) -> np.ndarray:
    """A copy with NaN where an angle wraps (jumps by over 180°), so that plotted lines break
    there instead of drawing a vertical stroke. The values are not changed otherwise."""
    out = a.astype(float).copy()
    jumps = np.abs(np.diff(out)) > 180.0
    out[1:][jumps] = np.nan
    return out


def plot(path: str, t_s: np.ndarray, unity: np.ndarray, ros: np.ndarray,
         ros_position: np.ndarray) -> None:
    """Writes the angles before (Unity) and after (ROS), and the ROS position, to a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom, position) = plt.subplots(3, 1, sharex=True, figsize=(10, 9))
    for column, label in zip(range(3), ["yaw (about +y, up)", "pitch (about +x, right)",
                                        "roll (about +z, forward)"]):
        top.plot(t_s, _gaps_at_wraps(wrap180(unity[:, column])), label=label, linewidth=1.2)
    top.set_title(f"before: Unity transform.eulerAngles ({UNITY_ANGLES}, left-handed, Y up)")
    top.set_ylabel("degrees")
    top.legend(loc="upper right", fontsize=8)
    top.grid(alpha=0.3)
    for column, label in zip([2, 1, 0], ["yaw (about +z, up)", "pitch (about +y, left)",
                                         "roll (about +x, forward)"]):
        bottom.plot(t_s, _gaps_at_wraps(ros[:, column]), label=label, linewidth=1.2)
    bottom.set_title(f"after: ROS REP 103 ({ROS_POSE}'s orientation, as {ROS_RPY})")
    bottom.set_ylabel("degrees")
    bottom.legend(loc="upper right", fontsize=8)
    bottom.grid(alpha=0.3)
    for column, label in enumerate(["x (east)", "y (north)", "z (up)"]):
        position.plot(t_s, ros_position[:, column], label=label, linewidth=1.2)
    position.set_title(f"after: the head's position in ROS ENU (item 'head' of {ROS_POSE})")
    position.set_ylabel("metres")
    position.set_xlabel("time [s]")
    position.legend(loc="upper right", fontsize=8)
    position.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(
    server: str,
    *,
    rate_hz: float = 72.0,
    duration_s: float = 30.0,
    batch_ms: float = 100.0,
    seed: int = 7,
    output: Optional[str] = "game_stream.png",
    timeout: float = 30.0,
) -> Dict[str, object]:
    """Runs the sample against ``server``; returns the summary's numbers."""
    path = head_tracking_path(rate_hz, duration_s, seed)
    t_ns, unity, unity_position = path["t_ns"], path["unity"], path["position"]
    batch_samples = max(1, int(round(rate_hz * batch_ms / 1000.0)))
    with orient.Client(server, timeout=timeout) as client:
        # 1. What the engine publishes: transform.rotation, x y z w.
        unity_quats = client.convert(unity, UNITY_ANGLES, UNITY_QUAT)
        # 2. The game stream, rotation and position, into ROS poses, batch by batch.
        ros_quats: List[np.ndarray] = []
        ros_positions: List[np.ndarray] = []
        flagged = rejected = results = offset = 0
        for result in client.stream(
            batches(unity_quats, unity_position, t_ns, batch_samples), UNITY_POSE, ROS_POSE,
            source_id="unity-headset", timeout=timeout,
        ):
            n = result.values.shape[0]
            if result.timestamps_ns is None or not np.array_equal(
                result.timestamps_ns, t_ns[offset : offset + n]
            ):
                raise orient.DataLossError(
                    grpc.StatusCode.DATA_LOSS,
                    f"batch {result.sequence}: the timestamps came back changed",
                )
            offset += n
            ros_quats.append(result.items["orientation"])
            ros_positions.append(result.items["head"])
            rejected += len(result.errors)
            flagged += int(result.gimbal_lock.sum())
            results += 1
        ros_q = np.concatenate(ros_quats) if ros_quats else np.empty((0, 4))
        ros_p = np.concatenate(ros_positions) if ros_positions else np.empty((0, 3))
        # 3. For the plot: ROS roll, pitch, yaw.
        ros_rpy = client.convert(ros_q, ROS_QUAT, ROS_RPY)

    deviation = {
        "yaw": float(np.max(np.abs(wrap180(ros_rpy[:, 2] - (90.0 - unity[:, 0]))))),
        "pitch": float(np.max(np.abs(wrap180(ros_rpy[:, 1] - unity[:, 1])))),
        "roll": float(np.max(np.abs(wrap180(ros_rpy[:, 0] + unity[:, 2])))),
    }
    # Metres: (east, north, up) in ROS are Unity's (x, z, y).
    position_deviation = float(np.max(np.abs(ros_p - unity_position[:, [0, 2, 1]])))
    if output:
        plot(output, t_ns * 1e-9, unity, ros_rpy, ros_p)
    return {
        "samples": int(unity.shape[0]),
        "batches": results,
        "batch_samples": batch_samples,
        "rate_hz": rate_hz,
        "rejected": rejected,
        "gimbal_locked": flagged,
        "first_unity_quat": unity_quats[0],
        "first_ros_quat": ros_q[0],
        "first_unity_position": unity_position[0],
        "first_ros_position": ros_p[0],
        "deviation_deg": deviation,
        "position_deviation_m": position_deviation,
        "ros_quats": ros_q,
        "ros_positions": ros_p,
        "unity_positions": unity_position,
        "ros_rpy": ros_rpy,
        "unity_angles": unity,
        "output": output,
    }


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="orientd's HOST:PORT")
    parser.add_argument("--rate", type=float, default=72.0, help="samples per second (60-90)")
    parser.add_argument("--duration", type=float, default=30.0, help="seconds of stream")
    parser.add_argument("--batch_ms", type=float, default=100.0, help="milliseconds per batch")
    parser.add_argument("--seed", type=int, default=7, help="the path's random seed")
    parser.add_argument("--output", default="game_stream.png", help="the PNG plot ('' for none)")
    args = parser.parse_args(argv)
    try:
        s = run(args.server, rate_hz=args.rate, duration_s=args.duration,
                batch_ms=args.batch_ms, seed=args.seed, output=args.output or None)
    except orient.OrientError as e:
        print(f"game_stream: {e}", file=sys.stderr)
        return 3
    np.set_printoptions(precision=5, suppress=True)
    print(f"game stream: {s['samples']} samples at {s['rate_hz']:g} Hz in {s['batches']} batches "
          f"of {s['batch_samples']}, {UNITY_POSE} -> {ROS_POSE}; {s['rejected']} rejected, "
          f"{s['gimbal_locked']} gimbal-locked")
    print(f"first sample: unity {s['first_unity_quat']} (x y z w) -> ros {s['first_ros_quat']}")
    print(f"first position: unity {s['first_unity_position']} (x east, y up, z north) -> ros "
          f"{s['first_ros_position']} (x east, y north, z up)")
    d = s["deviation_deg"]
    print(f"check: yaw_ros = 90 - yaw_unity, pitch equal, roll negated: max deviation "
          f"{d['yaw']:.3g}, {d['pitch']:.3g}, {d['roll']:.3g} deg; position (x, z, y): "
          f"{s['position_deviation_m']:.3g} m")
    if s["output"]:
        print(f"wrote {s['output']}")
    return 0 if s["rejected"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
