"""Client.stream's per-stream options against the real orientd: continuous, resample_hz,
max_gap_s / max_gap_ns, timestamp order, gaps and the summary."""

from __future__ import annotations

import math
import pathlib
import threading
from typing import List, Tuple

import numpy as np
import pytest

import orient

DATA = pathlib.Path(__file__).resolve().parents[2] / "client" / "examples" / "data"
EXACT = 1e-12  # slerp on one great circle reproduces the analytic rotation to rounding


def chunks(values: np.ndarray, times: np.ndarray, per: int) -> List[orient.Batch]:
    return [
        orient.Batch(values[i:i + per], timestamps_ns=times[i:i + per])
        for i in range(0, len(values), per)
    ]


def joined(results: List[orient.StreamResult]) -> Tuple[np.ndarray, np.ndarray]:
    values = np.concatenate([r.values for r in results])
    times = np.concatenate(
        [r.timestamps_ns if r.timestamps_ns is not None else np.empty(0, np.int64)
         for r in results]
    )
    return values, times


def angle(a: np.ndarray, b: np.ndarray) -> float:
    """The rotation angle between unit quaternions a and b (w x y z), robust near zero."""
    w = a @ b
    x = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2]
    y = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1]
    z = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0]
    return 2 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def test_sign_flipping_input_stays_continuous(client: orient.Client) -> None:
    half = np.linspace(0, 2 * math.pi, 300)  # a 720° turn about z
    q = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], axis=1)
    q[1::2] *= -1  # every other sample negated
    batches = [q[i:i + 50] for i in range(0, len(q), 50)]
    out = np.concatenate([r.values for r in client.stream(batches, "quat", "quat",
                                                          continuous=True)])
    assert (np.sum(out[1:] * out[:-1], axis=1) >= 0).all()
    canonical = np.concatenate([r.values for r in client.stream(batches, "quat", "quat")])
    assert (canonical[:, 0] >= 0).all()
    assert (np.sum(canonical[1:] * canonical[:-1], axis=1) < 0).any()


def test_yaw_through_180_unwraps(client: orient.Client) -> None:
    yaw = np.arange(150.0, 570.0, 0.5)
    ypr = np.stack([yaw, np.full_like(yaw, 10), np.full_like(yaw, -20)], axis=1)
    batches = [ypr[i:i + 64] for i in range(0, len(ypr), 64)]
    out = np.concatenate([r.values for r in client.stream(batches, "ypr:deg", "ypr:deg",
                                                          continuous=True)])
    np.testing.assert_allclose(out, ypr, atol=1e-9)
    plain = np.concatenate([r.values for r in client.stream(batches, "ypr:deg", "ypr:deg")])
    assert np.abs(np.diff(plain[:, 0])).max() > 359


def test_stream_through_gimbal_lock(client: orient.Client) -> None:
    pitch = np.arange(80.0, 101.0)
    ypr = np.stack([np.full_like(pitch, 30), pitch, np.full_like(pitch, 10)], axis=1)
    results = list(client.stream([ypr[:7], ypr[7:]], "ypr:deg", "ypr:deg", continuous=True))
    out = np.concatenate([r.values for r in results])
    locked = np.concatenate([r.gimbal_lock for r in results])
    assert locked[10]  # pitch exactly 90°
    assert np.abs(np.diff(out, axis=0)).max() < 1.5  # no jump in any angle
    assert out[10, 2] == pytest.approx(10, abs=1e-6)  # roll held through the lock
    assert results[-1].summary is not None
    assert results[-1].summary.gimbal_locked == int(locked.sum())


def test_resampling_a_constant_rate_rotation_is_exact(client: orient.Client) -> None:
    rng = np.random.default_rng(7)
    times = 5_000_003 + np.cumsum(rng.integers(2_000_000, 25_000_000, 150)).astype(np.int64)
    axis = np.array([0.48, -0.6, 0.64])
    omega = 2.1  # rad/s

    def analytic(t: np.ndarray) -> np.ndarray:
        half = 0.5 * omega * t * 1e-9
        return np.concatenate([np.cos(half)[:, None], np.sin(half)[:, None] * axis], axis=1)

    results = list(client.stream(chunks(analytic(times), times, 11), "quat", "quat",
                                 resample_hz=200))
    out, grid = joined(results)
    first, last = -(-times[0] // 5_000_000), times[-1] // 5_000_000
    np.testing.assert_array_equal(grid, np.arange(first, last + 1) * 5_000_000)
    want = analytic(grid)
    sign = np.where(np.sum(out * want, axis=1) < 0, -1.0, 1.0)[:, None]
    np.testing.assert_allclose(sign * out, want, rtol=0, atol=EXACT)
    assert sum(r.input_count for r in results) == len(times)
    s = results[-1].summary
    assert s is not None
    assert (s.samples_in, s.samples_out, s.errors, s.gaps) == (len(times), len(grid), 0, 0)


def test_gaps_and_out_of_order_samples(client: orient.Client) -> None:
    ms = 1_000_000
    ident = np.tile([1.0, 0, 0, 0], (3, 1))
    batches = [
        orient.Batch(ident, timestamps_ns=np.array([0, 10, 20]) * ms),
        orient.Batch(ident, timestamps_ns=np.array([15, 20, 30]) * ms),
        orient.Batch(ident[:2], timestamps_ns=np.array([500, 510]) * ms),
    ]
    r = list(client.stream(batches, "quat", "rpy", max_gap_s=0.1))
    assert [e.index for e in r[1].errors] == [0, 1]
    assert {e.code for e in r[1].errors} == {"SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER"}
    np.testing.assert_array_equal(r[1].good, [False, False, True])
    assert np.isnan(r[1].values[0]).all()
    assert r[0].gaps == [] and r[1].gaps == []
    assert r[2].gaps == [orient.Gap(30 * ms, 500 * ms, 0)]
    s = r[2].summary
    assert s is not None
    assert s.samples_in == 8 and s.samples_out == 8 and s.errors == 2 and s.gaps == 1
    assert s.errors_by_code == {"SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER": 2}
    # max_gap_ns says the same in nanoseconds.
    r = list(client.stream(batches, "quat", "rpy", max_gap_ns=100 * ms))
    assert r[2].gaps == [orient.Gap(30 * ms, 500 * ms, 0)]


def test_resampling_never_crosses_a_gap(client: orient.Client) -> None:
    ms = 1_000_000
    times = np.array([0, 7, 19, 33, 50, 400, 404, 431, 450]) * ms
    q = np.tile([1.0, 0, 0, 0], (len(times), 1))
    results = list(client.stream(chunks(q, times, 4), "quat", "quat", resample_hz=100,
                                 max_gap_s=0.1))
    _, grid = joined(results)
    want = np.concatenate([np.arange(0, 51, 10), np.arange(400, 451, 10)]) * ms
    np.testing.assert_array_equal(grid, want)
    gaps = [g for r in results for g in r.gaps]
    assert gaps == [orient.Gap(50 * ms, 400 * ms, 34)]
    assert results[-1].summary is not None
    assert results[-1].summary.skipped_grid_points == 34


def test_resampling_a_real_log_stays_between_the_bracketing_samples(
    client: orient.Client,
) -> None:
    log = np.loadtxt(DATA / "px4_x21_attitude.csv", delimiter=",", skiprows=1)
    times = log[:, 0].astype(np.int64) * 1000  # microseconds -> ns
    q = log[:, 4:8] / np.linalg.norm(log[:, 4:8], axis=1, keepdims=True)
    results = list(client.stream(chunks(q, times, 400), "quat@ned", "quat@ned",
                                 resample_hz=100))
    out, grid = joined(results)
    assert len(grid) > 100 and (grid % 10_000_000 == 0).all()
    after = np.searchsorted(times, grid, side="left")  # first input at or after each output
    for o, t, b in zip(out, grid, after):
        a = b if times[b] == t else b - 1
        assert angle(q[a], o) + angle(o, q[b]) <= angle(q[a], q[b]) + 1e-12, (t, a, b)


def test_two_concurrent_streams_do_not_mix(client: orient.Client) -> None:
    i = np.arange(2000)
    ypr = np.stack([150 + 0.2 * i, np.full(len(i), 5.0), np.full(len(i), -3.0)], axis=1)
    times = (1_000_000_000 + i * 7_000_000 + (i % 3) * 1_000_000).astype(np.int64)
    kinds = {"a": dict(continuous=True, resample_hz=50), "b": {}}

    def run(kind: str) -> Tuple[np.ndarray, np.ndarray]:
        return joined(list(client.stream(chunks(ypr, times, 25), "ypr:deg", "ypr:deg",
                                         **kinds[kind])))

    alone = {k: run(k) for k in kinds}
    got = {}
    threads = [threading.Thread(target=lambda k=k: got.__setitem__(k, run(k))) for k in kinds]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    for k in kinds:
        np.testing.assert_array_equal(got[k][0], alone[k][0])
        np.testing.assert_array_equal(got[k][1], alone[k][1])
    assert got["a"][0][:, 0].max() > 180 and got["b"][0][:, 0].max() <= 180
    np.testing.assert_array_equal(got["b"][1], times)


def test_bad_options_raise(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="one or the other"):
        list(client.stream([[[1, 0, 0, 0]]], "quat", "quat", max_gap_s=1, max_gap_ns=5))
    with pytest.raises(orient.InvalidArgumentError, match="batch.timestamps_ns"):
        list(client.stream([[[1, 0, 0, 0]]], "quat", "quat", resample_hz=10))
    with pytest.raises(orient.InvalidArgumentError, match="options.resample_hz: -3 is not"):
        list(client.stream([orient.Batch([[1, 0, 0, 0]], timestamps_ns=[1])], "quat", "quat",
                           resample_hz=-3))
