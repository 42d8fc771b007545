"""Detect: which convention a log's orientations are in, asked of the server from the log itself
(docs/conventions.md §10). This module checks the caller's arrays, cuts them into the Detect
call's requests and reads the answer into :class:`DetectResult`; every number in the answer
comes from the server.

Conventions of the input: orientations are (N, k) samples in the representation the caller
knows (or "auto"); the accelerometer is specific force, +g up at rest, in m/s² (or g); the
gyroscope is rad/s (or deg/s) in the IMU's axes; times are integer nanoseconds on one clock for
both streams.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, Iterator, List, Optional

import numpy as np

from orient import _wire
from orient._proto import detect_pb2, spec_pb2
from orient.errors import invalid_argument

__all__ = ["DetectCandidate", "DetectResult", "REPRESENTATIONS", "VERDICTS"]

#: The representation names the spec grammar uses (spec.proto), and "auto": every
#: representation with the orientation's value count.
REPRESENTATIONS: Dict[str, int] = {
    "auto": spec_pb2.REPRESENTATION_UNSPECIFIED,
    "quat": spec_pb2.REPRESENTATION_QUATERNION,
    "euler": spec_pb2.REPRESENTATION_EULER,
    "ypr": spec_pb2.REPRESENTATION_YPR,
    "rpy": spec_pb2.REPRESENTATION_RPY,
    "matrix": spec_pb2.REPRESENTATION_MATRIX,
    "axisangle": spec_pb2.REPRESENTATION_AXIS_ANGLE,
    "rotvec": spec_pb2.REPRESENTATION_ROTATION_VECTOR,
    "mrp": spec_pb2.REPRESENTATION_MRP,
}
_ACCEL_UNITS = {"m_s2": detect_pb2.ACCEL_UNIT_M_S2, "g": detect_pb2.ACCEL_UNIT_G}
_GYRO_UNITS = {"rad": spec_pb2.ANGLE_UNIT_RADIANS, "deg": spec_pb2.ANGLE_UNIT_DEGREES}

#: The verdicts, by their wire enum (a number newer than these stubs reads as its digits).
VERDICTS = {
    detect_pb2.DETECT_VERDICT_UNSPECIFIED: "unspecified",
    detect_pb2.DETECT_VERDICT_CONFIDENT: "confident",
    detect_pb2.DETECT_VERDICT_AMBIGUOUS: "ambiguous",
    detect_pb2.DETECT_VERDICT_INSUFFICIENT: "insufficient",
    detect_pb2.DETECT_VERDICT_NO_FIT: "no_fit",
}


@dataclass(frozen=True)
class DetectCandidate:
    """One reading of the orientations (or several that give the same rotation for every
    sample), as the server scored it.

    ``spec``: the ``from`` spec to type, without a frame (gravity and rates cannot tell a
    heading, the world's handedness or the body's forward axis); ``equivalent``: other
    spellings of the same rotations; ``world_up``: the world axis gravity's reaction points
    along under this reading (``"+z"``, ``"-z"``, ``"+y"``, …) and ``consistent_presets`` the
    frame presets whose world has that up axis; ``score``: lower is better (residual / g, plus
    the gyroscope misfit in rad/s); ``residual_m_s2``: the RMS of R·f about its mean;
    ``gravity_m_s2``: the length of that mean (g for the right reading); ``gyro_rms_rad_s``:
    the RMS of the derived rate minus the gyroscope, None without a gyroscope; ``notes``: other
    conventions this reading also describes (a JPL quaternion's, …).
    """

    spec: str
    equivalent: List[str]
    world_up: str
    consistent_presets: List[str]
    score: float
    residual_m_s2: float
    gravity_m_s2: float
    gyro_rms_rad_s: Optional[float]
    notes: List[str] = field(default_factory=list)


@dataclass(frozen=True)
class DetectResult:
    """The server's answer to :meth:`orient.Client.detect`.

    ``verdict``: ``"confident"`` (one reading fits, the next at least twice as badly),
    ``"ambiguous"`` (readings the log cannot tell apart), ``"insufficient"`` (too few pairs,
    too little attitude change, or a saturated accelerometer) or ``"no_fit"`` (no reading
    explains the data); ``reason``: why, in one sentence; ``candidates``: best first;
    ``undetermined``: what the data cannot tell, in words. Counts: ``orientation_samples``,
    ``imu_samples``, ``pairs`` (IMU samples paired with an orientation and used),
    ``saturated`` (IMU samples left out at an accelerometer's extreme reading), ``rejected``
    (IMU samples left out for a value NaN, infinite or beyond 1e6);
    ``attitude_range_rad``: the largest rotation from the first sample under the best reading;
    ``pair_tolerance_ns``: the pairing tolerance the server used; ``readings_tried``.
    """

    verdict: str
    reason: str
    candidates: List[DetectCandidate]
    undetermined: List[str]
    pairs: int
    saturated: int
    rejected: int
    orientation_samples: int
    imu_samples: int
    attitude_range_rad: float
    pair_tolerance_ns: int
    readings_tried: int

    @property
    def best(self) -> Optional[DetectCandidate]:
        """The best candidate, or None when the server ranked none."""
        return self.candidates[0] if self.candidates else None

    def to_dict(self) -> Dict[str, Any]:
        """The result as plain data, with the field names of ``orient detect --json``
        (``verdict``, ``candidates`` with ``spec``, ``equivalent``, ``world_up``,
        ``consistent_presets``, ``score``, ``residual_m_s2``, …, ``undetermined``). A number
        that is not finite becomes None (JSON's null)."""
        out = asdict(self)
        for candidate in out["candidates"]:
            for key, value in candidate.items():
                candidate[key] = _finite_or_none(value)
        out["attitude_range_rad"] = _finite_or_none(out["attitude_range_rad"])
        return out

    def to_json(self, indent: Optional[int] = None) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _finite_or_none(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True)
class DetectLog:
    """The caller's log, checked: arrays in the wire's types, and the call's options."""

    orientation: np.ndarray  # (N, k) float64
    orientation_ns: np.ndarray  # (N,) int64
    accel: np.ndarray  # (M, 3) float64
    gyro: Optional[np.ndarray]  # (M, 3) float64 or None
    imu_ns: np.ndarray  # (M,) int64
    options: detect_pb2.DetectOptions


def check_log(
    orientation: Any,
    orientation_times_ns: Any,
    accel: Any,
    imu_times_ns: Any,
    gyro: Any,
    representation: str,
    accel_unit: str,
    accel_sign: int,
    gyro_unit: str,
    pair_tolerance_ns: Optional[int],
) -> DetectLog:
    """Checks the arguments' shapes and types (InvalidArgumentError, a ValueError, naming the
    argument) and returns the log ready to send. Values are the server's to judge."""
    samples = _matrix(orientation, "orientation")
    n, k = samples.shape
    orientation_ns = _times(orientation_times_ns, n, "orientation_times_ns", "orientation")
    accel_values = _matrix(accel, "accel", columns=3)
    m = accel_values.shape[0]
    imu_ns = _times(imu_times_ns, m, "imu_times_ns", "accel")
    gyro_values = None
    if gyro is not None:
        gyro_values = _matrix(gyro, "gyro", columns=3)
        if gyro_values.shape[0] != m:
            raise invalid_argument(
                f"gyro: {gyro_values.shape[0]} samples, but accel has {m} (one gyroscope "
                "sample per accelerometer sample, at imu_times_ns)"
            )
    options = detect_pb2.DetectOptions(
        representation=_choice(representation, REPRESENTATIONS, "representation"),
        value_count=k,
        accel_unit=_choice(accel_unit, _ACCEL_UNITS, "accel_unit"),
        accel_sign=_sign(accel_sign),
        gyro_unit=_choice(gyro_unit, _GYRO_UNITS, "gyro_unit"),
        pair_tolerance_ns=_tolerance(pair_tolerance_ns),
    )
    return DetectLog(samples, orientation_ns, accel_values, gyro_values, imu_ns, options)


def requests(log: DetectLog, batch_size: int) -> Iterator[detect_pb2.DetectRequest]:
    """The Detect call's requests: the options on the first, then at most ``batch_size``
    samples (orientation and IMU together) per request, the two streams interleaved by time so
    that the server pairs them as they come."""
    n, m = log.orientation.shape[0], log.accel.shape[0]
    # Each stream keeps its own order (the server refuses times that decrease); a running
    # maximum makes both sortable so that the merge never reorders a stream.
    keys = np.concatenate(
        [np.maximum.accumulate(log.orientation_ns) if n else log.orientation_ns,
         np.maximum.accumulate(log.imu_ns) if m else log.imu_ns]
    )
    is_orientation = np.concatenate([np.ones(n, dtype=bool), np.zeros(m, dtype=bool)])
    merged = is_orientation[np.argsort(keys, kind="stable")]
    # Orientation samples before each cut of the merged stream; the IMU's follow.
    cuts = np.arange(0, n + m, batch_size)[1:]
    before = np.concatenate([[0], np.cumsum(merged)[cuts - 1], [n]]).astype(int)
    ends = np.concatenate([[0], cuts, [n + m]]).astype(int)
    for b in range(len(ends) - 1):
        request = detect_pb2.DetectRequest()
        if b == 0:
            request.options.CopyFrom(log.options)
        i0, i1 = before[b], before[b + 1]
        j0, j1 = ends[b] - i0, ends[b + 1] - i1
        if i1 > i0:
            _wire.fill_batch(
                request.orientation, log.orientation[i0:i1], log.orientation_ns[i0:i1]
            )
        if j1 > j0:
            _fill_imu(request.imu, log, j0, j1)
        yield request


def result(response: detect_pb2.DetectResponse) -> DetectResult:
    """Reads the server's answer."""
    return DetectResult(
        verdict=VERDICTS.get(response.verdict, str(response.verdict)),
        reason=response.reason,
        candidates=[_candidate(c) for c in response.candidates],
        undetermined=list(response.undetermined),
        pairs=response.pairs,
        saturated=response.saturated,
        rejected=response.rejected,
        orientation_samples=response.orientation_samples,
        imu_samples=response.imu_samples,
        attitude_range_rad=response.attitude_range_rad,
        pair_tolerance_ns=response.pair_tolerance_ns,
        readings_tried=response.readings_tried,
    )


def _candidate(c: detect_pb2.DetectCandidate) -> DetectCandidate:
    rms = c.gyro_rms_rad_s
    return DetectCandidate(
        spec=c.spec,
        equivalent=list(c.equivalent),
        world_up=c.world_up,
        consistent_presets=list(c.consistent_presets),
        score=c.score,
        residual_m_s2=c.residual_m_s2,
        gravity_m_s2=c.gravity_m_s2,
        gyro_rms_rad_s=None if math.isnan(rms) else rms,
        notes=list(c.notes),
    )


# ImuBatch's packed doubles (detect.proto), written as the arrays' bytes as _wire does.
_ACCEL_TAG = _wire._varint(1 << 3 | _wire._LENGTH_DELIMITED)
_GYRO_TAG = _wire._varint(2 << 3 | _wire._LENGTH_DELIMITED)


def _fill_imu(batch: detect_pb2.ImuBatch, log: DetectLog, j0: int, j1: int) -> None:
    raw = np.ascontiguousarray(log.accel[j0:j1], dtype="<f8").tobytes()
    data = _ACCEL_TAG + _wire._varint(len(raw)) + raw
    if log.gyro is not None:
        raw = np.ascontiguousarray(log.gyro[j0:j1], dtype="<f8").tobytes()
        data += _GYRO_TAG + _wire._varint(len(raw)) + raw
    batch.MergeFromString(data)
    batch.timestamps_ns.extend(log.imu_ns[j0:j1].tolist())


def _matrix(values: Any, name: str, columns: Optional[int] = None) -> np.ndarray:
    """``values`` as a C-contiguous (N, k) float64 array; k = ``columns`` if given."""
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise invalid_argument(f"{name}: not an array of numbers ({e})") from None
    shape = f"(N, {columns})" if columns else "(N, k)"
    if array.ndim != 2 or (columns is not None and array.shape[1] != columns):
        raise invalid_argument(f"{name}: expected shape {shape}, got shape {array.shape}")
    return np.ascontiguousarray(array)


def _times(times: Any, n: int, name: str, of: str) -> np.ndarray:
    """``times`` as n int64 nanoseconds, one per sample of ``of``."""
    if times is None:
        raise invalid_argument(f"{name}: required, one integer (ns) per sample of {of}")
    t = np.asarray(times)
    if t.ndim != 1 or t.shape[0] != n:
        raise invalid_argument(
            f"{name}: expected {n} timestamps (one per sample of {of}), got shape {t.shape}"
        )
    if n and not np.issubdtype(t.dtype, np.integer):
        raise invalid_argument(f"{name}: expected integers (nanoseconds), got dtype {t.dtype}")
    return np.ascontiguousarray(t, dtype=np.int64)


def _choice(value: Any, table: Dict[str, int], name: str) -> int:
    if not isinstance(value, str) or value not in table:
        raise invalid_argument(f"{name}={value!r} is not one of {', '.join(map(repr, table))}")
    return table[value]


def _sign(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value not in (1, -1):
        raise invalid_argument(
            f"accel_sign={value!r} is not 1 or -1 (-1: the accelerometer reads +g down at rest)"
        )
    return int(value)


def _tolerance(value: Any) -> int:
    if value is None:
        return 0  # the server's default
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value <= 0:
        raise invalid_argument(
            f"pair_tolerance_ns={value!r}: expected a positive integer (ns), or None for the "
            "server's default"
        )
    return int(value)
