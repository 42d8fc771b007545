"""orient.Client against the real orientd: convert, stream, describe, health."""

from __future__ import annotations

import importlib
import math
import os
import subprocess

import numpy as np
import pytest

import orient

SEED = 20261213


def seed_formula_quaternion(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """docs/conventions.md §6: the seed's rpy -> quaternion (w x y z), as the test's oracle."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


def random_quaternions(n: int, seed: int = SEED) -> np.ndarray:
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


# convert -----------------------------------------------------------------------------------

def test_convert_worked_case_ned_to_ros(client: orient.Client) -> None:
    out = client.convert([[1, 0, 0, 0]], "quat@ned", "ypr:deg@ros")
    assert out.shape == (1, 3)
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, [[90, 0, 0]])


def test_convert_single_sample_gives_one_row_back(client: orient.Client) -> None:
    out = client.convert([1, 0, 0, 0], "quat@ned", "ypr:deg@ros")
    assert out.shape == (3,)
    np.testing.assert_array_equal(out, [90, 0, 0])


def test_convert_agrees_with_the_seed_formula(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED)
    rpy = np.column_stack([
        rng.uniform(-math.pi, math.pi, 200),
        rng.uniform(-1.5, 1.5, 200),
        rng.uniform(-math.pi, math.pi, 200),
    ])
    q = client.convert(rpy, "rpy", "quat")
    want = np.array([seed_formula_quaternion(*row) for row in rpy])
    want *= np.sign(want[:, :1])  # the server's canonical sign: w >= 0
    np.testing.assert_allclose(q, want, atol=1e-14)
    back = client.convert(q, "quat", "rpy")
    np.testing.assert_allclose(back, rpy, atol=1e-12)


def test_convert_in_many_calls_equals_one_call(orientd: str) -> None:
    q = random_quaternions(100)
    with orient.Client(orientd, timeout=30, batch_size=7) as small, orient.Client(orientd) as big:
        np.testing.assert_array_equal(
            small.convert(q, "quat", "euler:zxz:deg"), big.convert(q, "quat", "euler:zxz:deg")
        )


def test_convert_empty_input_gives_empty_output(client: orient.Client) -> None:
    out = client.convert(np.empty((0, 4)), "quat", "matrix")
    assert out.shape == (0, 9)


def test_convert_accepts_lists_tuples_and_ints(client: orient.Client) -> None:
    out = client.convert(((1, 0, 0, 0), (0, 0, 0, 1)), "quat:xyzw", "quat")
    np.testing.assert_allclose(out, [[0, 1, 0, 0], [1, 0, 0, 0]])


def test_convert_wrong_width_is_invalid_argument(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError) as e:
        client.convert(np.zeros((4, 3)), "quat", "rpy")  # 12 values: a multiple of 4, yet wrong
    assert "values have 3 columns, but spec 'quat' takes 4 (w x y z)" in e.value.message
    with pytest.raises(orient.InvalidArgumentError):
        client.convert(np.zeros((1, 3)), "quat", "rpy")  # 3 values: the server refuses


def test_convert_bad_samples_raise_with_their_rows(orientd: str) -> None:
    values = np.tile([1.0, 0, 0, 0], (10, 1))
    values[1] = 0  # a zero quaternion
    values[7, 2] = np.nan
    with orient.Client(orientd, batch_size=3) as c:  # the bad rows fall in different calls
        with pytest.raises(orient.BadSamplesError) as e:
            c.convert(values, "quat", "rpy")
    err = e.value
    assert isinstance(err, orient.InvalidArgumentError) and isinstance(err, orient.OrientError)
    assert [s.index for s in err.errors] == [1, 7]
    assert err.errors[0].code == "SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL"
    assert err.errors[1].code == "SAMPLE_ERROR_CODE_NON_FINITE"
    assert "quaternion norm 0" in err.errors[0].message
    assert "2 sample(s) rejected; row 1" in str(err)
    assert np.isnan(err.values[1]).all() and np.isnan(err.values[7]).all()
    np.testing.assert_array_equal(err.values[0], [0, 0, 0])


def test_convert_on_error_nan_returns_nan_rows(client: orient.Client) -> None:
    out = client.convert([[1, 0, 0, 0], [0, 0, 0, 0]], "quat", "rpy", on_error="nan")
    np.testing.assert_array_equal(out[0], [0, 0, 0])
    assert np.isnan(out[1]).all()
    with pytest.raises(orient.InvalidArgumentError, match="on_error='ignore'"):
        client.convert([[1, 0, 0, 0]], "quat", "rpy", on_error="ignore")


def test_convert_bad_spec_names_the_word(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError) as e:
        client.convert([[1, 0, 0, 0]], "quat:deg", "rpy")
    assert e.value.code.name == "INVALID_ARGUMENT"
    assert "option 'deg' does not apply to quat" in e.value.message
    with pytest.raises(orient.InvalidArgumentError, match="frame"):
        client.convert([[1, 0, 0, 0]], "quat@ned", "rpy")
    with pytest.raises(orient.InvalidArgumentError, match="non-empty string"):
        client.convert([[1, 0, 0, 0]], "", "rpy")


def test_convert_rejects_what_is_not_an_array_of_numbers(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="not an array of numbers"):
        client.convert([["a", "b", "c", "d"]], "quat", "rpy")
    with pytest.raises(orient.InvalidArgumentError, match=r"shape \(N, k\)"):
        client.convert(np.zeros((2, 2, 4)), "quat", "rpy")


# stream ------------------------------------------------------------------------------------

def test_stream_one_result_per_batch_in_order(client: orient.Client) -> None:
    q = random_quaternions(300)
    sizes = [1, 0, 17, 64, 5, 100, 113]
    offsets = np.cumsum([0] + sizes)

    def batches():  # a generator: consumed as the stream goes
        for a, b in zip(offsets[:-1], offsets[1:]):
            yield q[a:b]

    results = list(client.stream(batches(), "quat", "rotvec", timeout=30))
    assert [r.sequence for r in results] == list(range(1, len(sizes) + 1))
    assert [r.values.shape for r in results] == [(n, 3) for n in sizes]
    assert results[0].conversion is not None
    assert results[0].conversion.output_names == ["vx", "vy", "vz"]
    assert all(r.conversion is None for r in results[1:])
    np.testing.assert_array_equal(
        np.concatenate([r.values for r in results]), client.convert(q, "quat", "rotvec")
    )


def test_stream_timestamps_and_source_id_come_back(client: orient.Client) -> None:
    t = np.array([1403715524922000001, 1403715524947000001], dtype=np.int64)
    (result,) = client.stream(
        [orient.Batch([[1, 0, 0, 0], [0, 1, 0, 0]], timestamps_ns=t)], "quat", "quat",
        source_id="vicon",
    )
    np.testing.assert_array_equal(result.timestamps_ns, t)
    assert result.source_id == "vicon"
    with pytest.raises(orient.InvalidArgumentError, match="expected 2 timestamps"):
        list(client.stream([orient.Batch([[1, 0, 0, 0], [1, 0, 0, 0]], timestamps_ns=[1])],
                           "quat", "quat"))


def test_stream_flags_gimbal_lock(client: orient.Client) -> None:
    (result,) = client.stream([[[10, 90, 5], [10, 45, 5]]], "ypr:deg", "ypr:deg")
    np.testing.assert_array_equal(result.gimbal_lock, [True, False])
    assert result.values[0, 2] == 0  # the third angle set to zero, the rotation in the first
    (result,) = client.stream([[[1, 0, 0, 0]]], "quat", "matrix")
    np.testing.assert_array_equal(result.gimbal_lock, [False])


def test_stream_bad_sample_keeps_the_stream_open(client: orient.Client) -> None:
    batches = [[[1, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0]], [[0, 0, 0, 1]]]
    first, second = client.stream(batches, "quat", "rpy")
    assert not first.ok and second.ok
    assert [e.index for e in first.errors] == [1]
    np.testing.assert_array_equal(first.good, [True, False, True])
    assert np.isnan(first.values[1]).all()
    np.testing.assert_allclose(second.values, [[0, 0, math.pi]])


def test_stream_batch_may_change_the_specs(client: orient.Client) -> None:
    results = list(client.stream(
        [[[1, 0, 0, 0]], orient.Batch([[1, 0, 0, 0]], to_spec="ypr:deg@ros",
                                      from_spec="quat@ned"), [[1, 0, 0, 0]]],
        "quat", "matrix",
    ))
    assert results[0].values.shape == (1, 9)
    assert results[1].conversion is not None and results[1].conversion.to_spec == "ypr:deg@ros"
    np.testing.assert_array_equal(results[1].values, [[90, 0, 0]])
    np.testing.assert_array_equal(results[2].values, [[90, 0, 0]])


def test_stream_bad_spec_raises(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="'sideways'"):
        list(client.stream([[[1, 0, 0, 0]]], "quat:sideways", "rpy"))


def test_stream_wrong_width_raises(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="batch 1 has 3 columns"):
        list(client.stream([np.zeros((4, 3))], "quat", "rpy"))


def test_stream_bad_batch_raises_after_the_results_before_it(client: orient.Client) -> None:
    got = []
    with pytest.raises(orient.InvalidArgumentError, match="batch 3"):
        for result in client.stream(
            [[[1, 0, 0, 0]], [[1, 0, 0, 0]], np.zeros((1, 2, 4))], "quat", "rpy"
        ):
            got.append(result.sequence)
    assert got == [1, 2]


def test_stream_leaving_early_cancels_and_the_client_goes_on(client: orient.Client) -> None:
    sent = []

    def endless():
        for i in range(10000):  # bounded all the same
            sent.append(i)
            yield [[1, 0, 0, 0]]

    for result in client.stream(endless(), "quat", "rpy"):
        assert result.sequence == 1
        break
    assert len(sent) < 10000
    np.testing.assert_array_equal(client.convert([[1, 0, 0, 0]], "quat", "rpy"), [[0, 0, 0]])


def test_stream_of_nothing_yields_nothing(client: orient.Client) -> None:
    assert list(client.stream([], "quat", "rpy")) == []


# describe, health, the package -------------------------------------------------------------

def test_describe(client: orient.Client) -> None:
    d = client.describe()
    assert d.api_version == "orient.v1"
    names = {r.name: list(r.value_names) for r in d.representations}
    assert names["quat"] == ["w", "x", "y", "z"]
    assert names["rpy"] == ["roll", "pitch", "yaw"]
    presets = {p.name: (p.world, p.body) for p in d.presets}
    assert presets["ned"] == ("NED", "FRD") and presets["unity"] == ("EUN", "RUF")
    assert d.limits.max_batch_samples > 0
    # orientd's defaults: --max_streams=4096, --stream_idle_timeout=10m.
    assert (d.limits.max_streams, d.limits.stream_idle_timeout_ms) == (4096, 600_000)


def test_health(client: orient.Client) -> None:
    assert client.health() == "SERVING"
    assert client.health("orient.v1.OrientService") == "SERVING"
    with pytest.raises(orient.NotFoundError) as e:
        client.health("no.such.Service")
    assert e.value.code.name == "NOT_FOUND"


def test_closed_client_raises(orientd: str) -> None:
    c = orient.Client(orientd)
    with c:
        assert c.health() == "SERVING"
    with pytest.raises(orient.OrientError) as e:
        c.describe()
    assert e.value.code.name == "FAILED_PRECONDITION"
    with pytest.raises(orient.OrientError):
        list(c.stream([[[1, 0, 0, 0]]], "quat", "rpy"))


def test_package_exports_its_api_and_keeps_the_stubs_private() -> None:
    for name in orient.__all__:
        assert hasattr(orient, name), name
    importlib.import_module("orient._proto")  # the private stubs, generated by the build
    assert os.path.exists(os.path.join(os.path.dirname(orient.__file__), "py.typed"))
    with pytest.raises(ImportError):
        __import__("orient.v1")


def test_imports_in_a_fresh_debian_python() -> None:
    r = subprocess.run(
        ["/usr/bin/python3", "-c", "import orient; print(orient.Client.__name__)"],
        capture_output=True, text=True, timeout=60, env=dict(os.environ),
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "Client"
