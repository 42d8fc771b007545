"""Derived items and mean resampling (docs/conventions.md §9) through the Python client and
the real orientd, held to independent oracles: a rotation at a constant body rate (whose rate
the estimator must give exactly), the quadratic-through-neighbours formula written here with
scipy's rotation vectors on a real log (EuRoC V1_02), and scipy's ``Rotation.mean`` (the
chordal L2 mean) for mean resampling, on seeded random clusters and on the real log."""

from __future__ import annotations

import pathlib
from typing import List, Tuple

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import orient

SEED = 20261218
EUROC = (pathlib.Path(__file__).resolve().parents[2] / "client" / "examples" / "data"
         / "euroc_v102_gt.csv")
OMEGA = np.array([0.3, -0.5, 0.8])  # rad/s, body axes
START = Rotation.from_rotvec([0.2, -0.4, 0.6])
# The estimator is exact for a constant body rate (log(q_k⁻¹ q_i) = ω·(t_i − t_k) is linear);
# rounding of log() over a 10 ms step divided by the step leaves ~1e-13 rad/s.
RATE_TOL = 1e-9
# A mean of up to a few hundred unit quaternions, eigen-solved on each side.
MEAN_TOL = 1e-9


def wxyz(r: Rotation) -> np.ndarray:
    return np.roll(r.as_quat(), 1, axis=-1)


def from_wxyz(q: np.ndarray) -> Rotation:
    return Rotation.from_quat(np.roll(np.asarray(q), -1, axis=-1))


def uneven_times(n: int, start: int = 1_000_000_000) -> np.ndarray:
    """10 ms steps plus 0 to 3 ms, deterministic."""
    steps = 10_000_000 + (np.arange(1, n) * 37 % 7) * 500_000
    return np.concatenate([[start], start + np.cumsum(steps)]).astype(np.int64)


def constant_rate(times: np.ndarray) -> Rotation:
    return START * Rotation.from_rotvec(np.outer((times - times[0]) * 1e-9, OMEGA))


def batches(q: np.ndarray, times: np.ndarray, size: int) -> List[orient.Batch]:
    return [orient.Batch(q[i : i + size], times[i : i + size]) for i in range(0, len(q), size)]


def gather(results: List[orient.StreamResult]) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every output of a stream: values, timestamps, derived status names."""
    values = np.concatenate([r.values for r in results])
    times = np.concatenate(
        [r.timestamps_ns if r.timestamps_ns is not None else np.empty(0, np.int64)
         for r in results]
    )
    status = np.concatenate([r.derived_status for r in results])
    return values, times, status


def quat_close(got: np.ndarray, want: np.ndarray, tol: float) -> np.ndarray:
    """Row-wise: q and −q are the same rotation."""
    return np.minimum(np.linalg.norm(got - want, axis=-1),
                      np.linalg.norm(got + want, axis=-1)) <= tol


def euroc() -> Tuple[np.ndarray, np.ndarray]:
    data = np.loadtxt(EUROC, delimiter=",", comments="#")
    return data[:, 0].astype(np.int64), data[:, 4:8]


# Derived rates ------------------------------------------------------------------------------


def test_body_rate_of_a_constant_rate_rotation_comes_one_behind(client: orient.Client) -> None:
    times = uneven_times(40)
    q = wxyz(constant_rate(times))
    results = list(client.stream(batches(q, times, 7), "quat", "quat+angvel:body:derived"))
    # One result per batch, then the end-of-stream one.
    assert [r.sequence for r in results] == [1, 2, 3, 4, 5, 6, 6]
    assert [r.end_of_stream for r in results] == [False] * 6 + [True]
    assert [r.input_count for r in results] == [7, 7, 7, 7, 7, 5, 0]
    # Each sample is answered when its successor arrives: the first batch answers 6.
    assert [len(r.values) for r in results] == [6, 7, 7, 7, 7, 5, 1]
    np.testing.assert_array_equal(results[0].timestamps_ns, times[:6])
    values, out_times, status = gather(results)
    np.testing.assert_array_equal(out_times, times)
    assert quat_close(values[:, :4], q, 1e-12).all()
    assert status[0] == "unavailable" and np.isnan(values[0, 4:]).all()
    assert (status[1:-1] == "centred").all()
    assert status[-1] == "one_sided"
    np.testing.assert_allclose(values[1:, 4:], np.tile(OMEGA, (39, 1)), rtol=0, atol=RATE_TOL)
    assert results[-1].items["angvel1"].shape == (1, 3)
    s = results[-1].summary
    assert (s.samples_in, s.samples_out, s.derived_one_sided, s.derived_unavailable) == (
        40, 40, 1, 1)
    assert results[-2].summary.derived_one_sided == 0  # counted when it is output


def test_world_rate_in_degrees_is_the_body_rate_rotated(client: orient.Client) -> None:
    times = uneven_times(25)
    r = constant_rate(times)
    results = list(client.stream(batches(wxyz(r), times, 4), "quat",
                                 "quat+w=angvel:world:derived:deg"))
    values, _, status = gather(results)
    want = np.degrees(r.apply(OMEGA))
    assert results[0].conversion.output_names[4:] == ["w.x", "w.y", "w.z"]
    np.testing.assert_allclose(values[1:, 4:], want[1:], rtol=0, atol=np.degrees(RATE_TOL))
    assert status.tolist() == ["unavailable"] + ["centred"] * 23 + ["one_sided"]


def quadratic_rate(r: Rotation, t: np.ndarray, k: int, i1: int, i2: int) -> np.ndarray:
    """The oracle: the derivative at 0 of the quadratic through (t1, r1), (0, 0), (t2, r2),
    r_i = log(q_k⁻¹ q_i) as scipy's rotation vector (body axes), times in seconds."""
    t1, t2 = (t[i1] - t[k]) * 1e-9, (t[i2] - t[k]) * 1e-9
    r1, r2 = (r[k].inv() * r[i1]).as_rotvec(), (r[k].inv() * r[i2]).as_rotvec()
    return (t2 * t2 * r1 - t1 * t1 * r2) / (t1 * t2 * (t2 - t1))


def test_body_rates_of_a_real_log_follow_the_quadratic_formula(client: orient.Client) -> None:
    times, q = euroc()
    times, q = times[:400], q[:400]
    r = from_wxyz(q)
    results = list(client.stream(batches(q, times, 64), "quat", "quat+angvel:body:derived"))
    values, out_times, status = gather(results)
    np.testing.assert_array_equal(out_times, times)
    want = np.array([quadratic_rate(r, times, k, k - 1, k + 1) for k in range(1, 399)])
    # 25 ms steps; 6-digit quaternions: the same numbers on both sides, so only rounding.
    np.testing.assert_allclose(values[1:399, 4:], want, rtol=0, atol=1e-9)
    # The last: the quadratic through its two predecessors.
    np.testing.assert_allclose(values[399, 4:], quadratic_rate(r, times, 399, 397, 398),
                               rtol=0, atol=1e-9)
    assert status[-1] == "one_sided"


def test_gaps_and_bad_samples_make_rates_unavailable(client: orient.Client) -> None:
    times = uneven_times(12)
    times[8:] += 1_000_000_000  # a 1 s gap between samples 7 and 8
    q = wxyz(constant_rate(times))
    q[4] = [0, 0, 0, 0]  # a bad sample
    results = list(client.stream(batches(q, times, 5), "quat", "quat+angvel:body:derived",
                                 max_gap_s=0.1))
    values, out_times, status = gather(results)
    # Bad samples are answered too, in order, as NaN rows.
    np.testing.assert_array_equal(out_times, times)
    assert np.isnan(values[4]).all()
    assert results[0].errors[0].index == 4
    assert results[0].errors[0].code == "SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL"
    unavailable = {0, 3, 5, 7, 8}  # start, beside the bad sample, beside the gap
    for k in range(12):
        if k == 4:
            continue
        want = "unavailable" if k in unavailable else ("one_sided" if k == 11 else "centred")
        assert status[k] == want, k
        assert np.isnan(values[k, 4:]).all() == (k in unavailable), k
        if k not in unavailable:
            np.testing.assert_allclose(values[k, 4:], OMEGA, rtol=0, atol=RATE_TOL)
    s = results[-1].summary
    assert (s.errors, s.gaps, s.derived_one_sided, s.derived_unavailable) == (1, 1, 1, 5)


def test_a_plain_stream_has_no_derived_status_and_no_end_result(client: orient.Client) -> None:
    times = uneven_times(6)
    results = list(client.stream([orient.Batch(wxyz(constant_rate(times)), times)], "quat",
                                 "rpy"))
    assert len(results) == 1 and not results[0].end_of_stream
    assert results[0].derived_status is None
    assert results[0].summary.derived_unavailable == 0


def test_derived_items_need_a_stream_and_timestamps(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="stream"):
        client.convert([[1, 0, 0, 0]], "quat", "quat+angvel:body:derived")
    with pytest.raises(orient.InvalidArgumentError, match="timestamps_ns"):
        list(client.stream([np.array([[1.0, 0, 0, 0]] * 3)], "quat",
                           "quat+angvel:body:derived"))


# Mean resampling ----------------------------------------------------------------------------


def test_resample_method_is_checked(client: orient.Client) -> None:
    times = uneven_times(3)
    q = wxyz(constant_rate(times))
    with pytest.raises(orient.InvalidArgumentError, match="resample_method='median'"):
        list(client.stream([orient.Batch(q, times)], "quat", "quat", resample_hz=5,
                           resample_method="median"))
    with pytest.raises(orient.InvalidArgumentError, match="resample_hz"):
        list(client.stream([orient.Batch(q, times)], "quat", "quat", resample_method="mean"))


def window_means(times: np.ndarray, q: np.ndarray, period: int) -> Tuple[np.ndarray, np.ndarray]:
    """The oracle: grid times k·P and scipy's mean of the samples in [kP − P/2, kP + P/2)."""
    k = (times + period // 2) // period  # positive times: floor
    grid, first = np.unique(k, return_index=True)
    means = [wxyz(from_wxyz(q[k == g]).mean()) for g in grid]
    return grid * period, np.array(means)


def test_mean_resampling_of_random_clusters_is_scipys_mean(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED)
    period = 200_000_000  # 5 Hz
    times, q = [], []
    for w in range(1, 31):  # windows 1..30, each a cluster about its own centre
        centre = Rotation.random(random_state=rng.integers(1 << 31))
        # 1 to 11 distinct times inside the window [wP − P/2, wP + P/2).
        t = np.unique(rng.integers(w * period - period // 2, w * period + period // 2,
                                   size=int(rng.integers(1, 12))))
        m = len(t)
        spread = Rotation.from_rotvec(rng.normal(scale=0.3, size=(m, 3)))
        cluster = wxyz(centre * spread)
        cluster[rng.random(m) < 0.5] *= -1  # either sign: the mean takes q and −q alike
        times.append(t)
        q.append(cluster)
    times, q = np.concatenate(times).astype(np.int64), np.concatenate(q)
    results = list(client.stream(batches(q, times, 9), "quat", "quat", resample_hz=5,
                                 resample_method="mean"))
    assert results[-1].end_of_stream and len(results[-1].values) == 1  # the last window
    values = np.concatenate([r.values for r in results])
    out_times = np.concatenate([r.timestamps_ns for r in results if r.timestamps_ns is not None])
    grid, want = window_means(times, q, period)
    np.testing.assert_array_equal(out_times, grid)
    bad = ~quat_close(values, want, MEAN_TOL)
    assert not bad.any(), (np.nonzero(bad), values[bad], want[bad])
    assert (values[:, 0] >= 0).all()  # canonical
    assert all(r.derived_status is None for r in results)


def test_mean_resampling_of_a_real_log_is_scipys_mean(client: orient.Client) -> None:
    times, q = euroc()
    period = 100_000_000  # 10 Hz from 40 Hz: 4 samples a window
    results = list(client.stream(batches(q, times, 256), "quat", "quat", resample_hz=10,
                                 resample_method="mean"))
    values = np.concatenate([r.values for r in results])
    out_times = np.concatenate([r.timestamps_ns for r in results if r.timestamps_ns is not None])
    grid, want = window_means(times, q, period)
    np.testing.assert_array_equal(out_times, grid)
    assert quat_close(values, want, MEAN_TOL).all()
    s = results[-1].summary
    assert (s.samples_in, s.samples_out, s.skipped_grid_points) == (len(times), len(grid), 0)
    # Slerp's point samples differ from the means: the body moves within a window.
    slerp = np.concatenate([r.values for r in client.stream(
        batches(q, times, 256), "quat", "quat", resample_hz=10)])
    assert len(slerp) <= len(values) and not quat_close(slerp, values[: len(slerp)], 1e-6).all()
