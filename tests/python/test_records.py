"""Records (docs/conventions.md §8) through the Python client and the real orientd, held to a
numpy oracle: axis changes as signed permutations from the frames' triads, det(C) for axial
items, re-expression by the rotation of the sample's own quaternion, C·Σ·Cᵀ for covariances."""

from __future__ import annotations

import math
from typing import Dict, Tuple

import numpy as np
import pytest

import orient

SEED = 20261217
PX4 = "quat+gyro=angvel:body+accel=vec:body@ned"
ROS_IMU = "quat+gyro=angvel:body+accel=vec:body@ros"
UNITY_TRANSFORM = "quat:xyzw+vec:world@unity"
ROS_TRANSFORM = "quat:xyzw+vec:world@ros"
# Exact maps (signed permutations, products with √½) round once per value, and the
# re-expression by R adds a few more: 1e-12 of the values' scale is far above that.
TIGHT = 1e-12

# The oracle ---------------------------------------------------------------------------------

# Where each letter points in the reference forward-left-up triad (docs/conventions.md §5).
_LETTERS = {"F": (1, 0, 0), "B": (-1, 0, 0), "L": (0, 1, 0), "R": (0, -1, 0),
            "U": (0, 0, 1), "D": (0, 0, -1)}
_COMPASS = {"N": "F", "S": "B", "E": "R", "W": "L"}
_PRESETS = {"ros": ("ENU", "FLU"), "ned": ("NED", "FRD"), "unity": ("EUN", "RUF"),
            "unreal": ("NEU", "FRU")}


def triad(letters: str) -> np.ndarray:
    """T: columns are where +x, +y, +z point in the reference triad."""
    return np.column_stack([_LETTERS[_COMPASS.get(c, c)] for c in letters]).astype(float)


def axis_changes(a: str, b: str) -> Tuple[np.ndarray, np.ndarray]:
    """(C_w, C_b) from preset a to preset b: C = T_bᵀ·T_a (docs/conventions.md §5)."""
    (wa, ba), (wb, bb) = _PRESETS[a], _PRESETS[b]
    return triad(wb).T @ triad(wa), triad(bb).T @ triad(ba)


def rotation(q: np.ndarray) -> np.ndarray:
    """The rotation matrices (N, 3, 3) of Hamilton quaternions (N, 4), w x y z, any norm."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def slerp(q0: np.ndarray, q1: np.ndarray, u: float) -> np.ndarray:
    """Shoemake's slerp of unit quaternions along the shorter arc."""
    q0, q1 = q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1)
    d = float(q0 @ q1)
    if d < 0:
        q1, d = -q1, -d
    theta = math.acos(min(1.0, d))
    if theta < 1e-12:
        return q0
    return (math.sin((1 - u) * theta) * q0 + math.sin(u * theta) * q1) / math.sin(theta)


def apply(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m·v row by row; m is (3, 3) or (N, 3, 3)."""
    return np.einsum("...ij,...j->...i", m, v)


def sandwich(m: np.ndarray, s: np.ndarray) -> np.ndarray:
    """m·Σ·mᵀ row by row."""
    return np.einsum("...ij,...jk,...lk->...il", m, s, m)


def random_unit_quaternions(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def random_spd(rng: np.random.Generator, n: int, d: int) -> np.ndarray:
    """n random symmetric positive-definite d×d matrices of mixed scales."""
    a = rng.normal(size=(n, d, d)) * rng.uniform(0.01, 3.0, size=(n, 1, 1))
    return np.einsum("nij,nkj->nik", a, a) + 1e-3 * np.eye(d)


def assert_rotations_equal(q_server: np.ndarray, r_want: np.ndarray) -> None:
    """Compares rotations, not coefficients (q and −q are the same rotation)."""
    np.testing.assert_allclose(rotation(q_server), r_want, rtol=0, atol=TIGHT)


def assert_relative(got: np.ndarray, want: np.ndarray, what: str) -> None:
    """Each sample's error within TIGHT of its own largest entry."""
    scale = np.max(np.abs(want.reshape(want.shape[0], -1)), axis=1)
    err = np.max(np.abs((got - want).reshape(want.shape[0], -1)), axis=1)
    worst = int(np.argmax(err / scale))
    assert err[worst] <= TIGHT * scale[worst], (what, worst, got[worst], want[worst])


def test_oracle_reproduces_the_worked_table() -> None:
    # docs/conventions.md §8, "Every preset pair, worked": unity -> ros and ned -> ros.
    v = np.array([1.0, 2.0, 3.0])
    c_w, c_b = axis_changes("unity", "ros")
    assert np.linalg.det(c_w) == pytest.approx(-1) and np.linalg.det(c_b) == pytest.approx(-1)
    np.testing.assert_array_equal(c_w @ v, [1, 3, 2])
    np.testing.assert_array_equal(c_b @ v, [3, -1, 2])
    np.testing.assert_array_equal(np.linalg.det(c_w) * c_w @ v, [-1, -3, -2])
    np.testing.assert_array_equal(np.linalg.det(c_b) * c_b @ v, [-3, 1, -2])
    c_w, c_b = axis_changes("ned", "ros")
    np.testing.assert_array_equal(c_w @ v, [2, 1, -3])
    np.testing.assert_array_equal(c_b @ v, [1, -2, -3])


# Conversions against the oracle -------------------------------------------------------------

def px4_imu(n: int, seed: int = SEED) -> Dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {"orientation": random_unit_quaternions(rng, n),
            "gyro": rng.normal(0, 0.5, (n, 3)),
            "accel": rng.normal(0, 3, (n, 3)) + [0, 0, -9.81]}


def test_px4_imu_to_ros_in_body_axes(client: orient.Client) -> None:
    imu = px4_imu(200)
    rows = np.hstack([imu["orientation"], imu["gyro"], imu["accel"]])
    r = client.convert_records(rows, PX4, ROS_IMU)
    c_w, c_b = axis_changes("ned", "ros")
    r_a = rotation(imu["orientation"])
    assert_rotations_equal(r.items["orientation"], c_w @ r_a @ c_b.T)
    # Axial: det(C_b)·C_b (here det = +1: a right-handed pair); polar: C_b.
    np.testing.assert_allclose(r.items["gyro"], apply(np.linalg.det(c_b) * c_b, imu["gyro"]),
                               rtol=0, atol=TIGHT)
    np.testing.assert_allclose(r.items["accel"], apply(c_b, imu["accel"]), rtol=0, atol=TIGHT)
    np.testing.assert_array_equal(r.values, client.convert(rows, PX4, ROS_IMU))


def test_px4_imu_to_ros_with_the_force_in_world_axes(client: orient.Client) -> None:
    to = "quat+gyro=angvel:body+accel=vec:world@ros"
    # docs/conventions.md §8's worked case: level, facing north, turning right, at rest.
    r = client.convert_records([1, 0, 0, 0, 0, 0, 0.1, 0, 0, -9.81], PX4, to)
    h = math.sqrt(0.5)
    np.testing.assert_allclose(r.values, [h, 0, 0, h, 0, 0, -0.1, 0, 0, 9.81], atol=1e-15)
    # Random samples: v_world = R_b · C_b · v_body, R_b the sample's rotation in ros.
    imu = px4_imu(200, SEED + 1)
    r = client.convert_records(imu, PX4, to)
    c_w, c_b = axis_changes("ned", "ros")
    r_b = c_w @ rotation(imu["orientation"]) @ c_b.T
    assert_rotations_equal(r.items[0], r_b)
    np.testing.assert_allclose(r.items["accel"], apply(r_b, apply(c_b, imu["accel"])),
                               rtol=0, atol=1e-11)
    np.testing.assert_allclose(r.items[1], apply(c_b, imu["gyro"]), rtol=0, atol=TIGHT)


def test_world_items_re_expressed_in_body_axes_by_the_transpose(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 2)
    q, v = random_unit_quaternions(rng, 100), rng.normal(0, 10, (100, 3))
    r = client.convert_records(np.hstack([q, v]), "quat+vec:world@ros", "quat+vec:body@ned")
    c_w, c_b = axis_changes("ros", "ned")
    r_b = c_w @ rotation(q) @ c_b.T
    want = apply(np.transpose(r_b, (0, 2, 1)), apply(c_w, v))  # v_body = R_bᵀ·C_w·v_world
    np.testing.assert_allclose(r.items["vec1"], want, rtol=0, atol=1e-11)


def test_unity_transform_to_ros(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 3)
    q_wxyz = random_unit_quaternions(rng, 100)
    position = rng.uniform(-50, 50, (100, 3))
    rows = np.hstack([q_wxyz[:, [1, 2, 3, 0]], position])  # Unity's x y z w, then x y z
    r = client.convert_records(rows, UNITY_TRANSFORM, ROS_TRANSFORM)
    assert r.conversion.output_names == ["x", "y", "z", "w", "vec1.x", "vec1.y", "vec1.z"]
    c_w, c_b = axis_changes("unity", "ros")
    assert_rotations_equal(r.items["orientation"][:, [3, 0, 1, 2]],
                           c_w @ rotation(q_wxyz) @ c_b.T)
    # A position is polar: the left-handed world's change applies as it is, (x, z, y).
    np.testing.assert_array_equal(r.items["vec1"], position[:, [0, 2, 1]])
    # An angular velocity is axial: det(C_w) = −1 flips it.
    omega = rng.normal(size=(100, 3))
    out = client.convert_records(np.hstack([rows[:, :4], omega]), "quat:xyzw+angvel:world@unity",
                                 "quat:xyzw+angvel:world@ros")
    np.testing.assert_array_equal(out.items["angvel1"], -omega[:, [0, 2, 1]])


def test_covariances_change_frame_and_stay_symmetric_psd(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 4)
    n = 150
    q = random_unit_quaternions(rng, n)
    gyro, accel = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    s_gyro, s_accel, s_pose = random_spd(rng, n, 3), random_spd(rng, n, 3), random_spd(rng, n, 6)
    src = "quat+gyro=angvel:body+cov:body+accel=vec:body+cov:body+pose=cov6:body@ned"
    dst = "quat+gyro=angvel:body+cov:body+accel=vec:world+cov:world+pose=cov6:world@ros"
    r = client.convert_records({"orientation": q, "gyro": gyro, "cov1": s_gyro, "accel": accel,
                                "cov2": s_accel, "pose": s_pose}, src, dst)
    assert [i.label for i in r.conversion.output_items] == [
        "orientation", "gyro", "cov1", "accel", "cov2", "pose"]
    c_w, c_b = axis_changes("ned", "ros")
    r_b = c_w @ rotation(q) @ c_b.T
    d_b = np.zeros((6, 6))  # cov6: blockdiag(C, det(C)·C), then blockdiag(R, R)
    d_b[:3, :3], d_b[3:, 3:] = c_b, np.linalg.det(c_b) * c_b
    r6 = np.zeros((n, 6, 6))
    r6[:, :3, :3] = r6[:, 3:, 3:] = r_b
    wants = {"cov1": sandwich(c_b, s_gyro), "cov2": sandwich(r_b, sandwich(c_b, s_accel)),
             "pose": sandwich(r6, sandwich(d_b, s_pose))}
    for label, want in wants.items():
        got = r.items[label]
        assert got.shape == want.shape
        assert_relative(got, want, label)
        np.testing.assert_array_equal(got, np.transpose(got, (0, 2, 1)))  # exactly symmetric
        eig = np.linalg.eigvalsh(got)
        assert (eig >= -TIGHT * np.abs(got).max(axis=(1, 2))[:, None]).all(), label
    np.testing.assert_allclose(r.items["accel"], apply(r_b, apply(c_b, accel)), atol=1e-11)


def test_cov6_cross_blocks_flip_into_a_left_handed_frame(client: orient.Client) -> None:
    # D = blockdiag(C, det(C)·C): with det = −1 the translation–rotation blocks change sign.
    s = random_spd(np.random.default_rng(SEED + 12), 30, 6)
    r = client.convert_records({"twist": s}, "twist=cov6:world@unity", "twist=cov6:world@ros")
    c_w, _ = axis_changes("unity", "ros")
    d = np.zeros((6, 6))
    d[:3, :3], d[3:, 3:] = c_w, np.linalg.det(c_w) * c_w
    want = sandwich(d, s)
    np.testing.assert_array_equal(r.items["twist"], want)  # a signed permutation: exact
    np.testing.assert_array_equal(r.items["twist"][:, :3, 3:], -(c_w @ s[:, :3, 3:] @ c_w.T))


def test_covariance_of_a_world_vector_swaps_north_and_east(client: orient.Client) -> None:
    # docs/conventions.md §8: diag(1, 2, 3) in ned is diag(2, 1, 3) in ros.
    out = client.convert_records([0, 0, 0, *np.diag([1.0, 2, 3]).ravel()],
                                 "vec:world+cov:world@ned", "vec:world+cov:world@ros")
    np.testing.assert_array_equal(out.items["cov1"], np.diag([2.0, 1, 3]))
    assert out.items["cov1"].shape == (3, 3)


def test_angvel_unit_scales_its_covariance_by_the_square(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 5)
    q, w, s = random_unit_quaternions(rng, 20), rng.normal(size=(20, 3)), random_spd(rng, 20, 3)
    r = client.convert_records({0: q, 1: w, 2: s}, "quat+angvel:body:deg+cov:body@ned",
                               "quat+angvel:body+cov:body@ned")
    k = math.pi / 180
    np.testing.assert_allclose(r.items[1], w * k, rtol=TIGHT, atol=0)
    assert_relative(r.items[2], s * k * k, "cov1")


def test_not_provided_and_zero_covariances_pass_and_are_counted(client: orient.Client) -> None:
    src, dst = "quat+vec:body+cov:body@ned", "quat+vec:world+cov:world@ros"
    not_provided = np.array([-1.0] + [0.0] * 8)
    rows = np.array([[1, 0, 0, 0, 1, 2, 3, *not_provided],
                     [1, 0, 0, 0, 1, 2, 3, *np.zeros(9)],
                     [1, 0, 0, 0, 1, 2, 3, *np.eye(3).ravel()]])
    r = client.convert_records(rows, src, dst)
    assert r.ok
    np.testing.assert_array_equal(r.items["cov1"][0].ravel(), not_provided)
    np.testing.assert_array_equal(r.items["cov1"][1], np.zeros((3, 3)))
    np.testing.assert_allclose(r.items["cov1"][2], np.eye(3), atol=1e-15)
    results = list(client.stream([rows, rows[:1]], src, dst))
    assert [res.summary.covariances_not_provided for res in results] == [1, 2]


# Items by name and index --------------------------------------------------------------------

def test_items_by_name_and_index_with_their_shapes(client: orient.Client) -> None:
    src = "quat+gyro=angvel:body+cov:body+vec:world+vec:body+cov6:world@ned"
    dst = "matrix+g=angvel:body+cov:body+p=vec:world+vec:body+cov6:world@ros"
    n = 7
    rng = np.random.default_rng(SEED + 6)
    parts = {"orientation": random_unit_quaternions(rng, n), "gyro": rng.normal(size=(n, 3)),
             "cov1": random_spd(rng, n, 3), "vec1": rng.normal(size=(n, 3)),
             "vec2": rng.normal(size=(n, 3)), "cov6_1": random_spd(rng, n, 6)}
    r = client.convert_records(parts, src, dst)
    # The output side's own names label its values; naming one vec never renames the other.
    assert list(r.items) == ["orientation", "g", "cov1", "p", "vec2", "cov6_1"]
    shapes = [(n, 9), (n, 3), (n, 3, 3), (n, 3), (n, 3), (n, 6, 6)]
    for i, (label, shape) in enumerate(zip(r.items, shapes)):
        assert r.items[label].shape == shape, label
        np.testing.assert_array_equal(r.items[i], r.items[label])
        assert np.shares_memory(r.items[i], r.values)  # views, no copies
    np.testing.assert_array_equal(r.items[-1], r.items["cov6_1"])
    np.testing.assert_array_equal(r.items["g"], r.values[:, 9:12])
    np.testing.assert_array_equal(r.items["cov1"].reshape(n, 9), r.values[:, 12:21])
    assert [(i.kind, i.offset, i.width) for i in r.conversion.output_items] == [
        ("orientation", 0, 9), ("angvel", 9, 3), ("cov", 12, 9), ("vec", 21, 3),
        ("vec", 24, 3), ("cov6", 27, 36)]
    for missing in ("gyro", 6, -7, "orientation.w"):
        with pytest.raises(KeyError, match="items: orientation, g, cov1"):
            r.items[missing]
    assert "gyro" not in r.items and "g" in r.items
    # The input side by its own labels.
    inputs = r.conversion.split_input(r.conversion.assemble(parts))
    np.testing.assert_array_equal(inputs["cov6_1"], parts["cov6_1"])
    # One sample: the items without N.
    one = client.convert_records({k: v[0] for k, v in parts.items()}, src, dst)
    assert one.values.shape == (63,)
    assert one.items["cov1"].shape == (3, 3) and one.items["g"].shape == (3,)
    np.testing.assert_array_equal(one.values, r.values[0])


def test_an_orientation_alone_is_one_item(client: orient.Client) -> None:
    r = client.convert_records([[1, 0, 0, 0]] * 3, "quat@ned", "ypr:deg@ros")
    assert list(r.items) == ["orientation"]
    np.testing.assert_array_equal(r.items["orientation"], [[90, 0, 0]] * 3)
    named = client.convert_records([1, 0, 0, 0], "att=quat@ned", "yaw_pitch_roll=ypr:deg@ros")
    np.testing.assert_array_equal(named.items["yaw_pitch_roll"], [90, 0, 0])


def test_items_from_a_server_that_predates_records(fake_server) -> None:
    with orient.Client(fake_server("none")) as c:
        results = list(c.stream([np.eye(4)], "quat", "quat"))
    assert [i.label for i in results[0].output_items] == ["orientation"]
    np.testing.assert_array_equal(results[0].items["orientation"], np.eye(4))


# Bad samples ---------------------------------------------------------------------------------

IMU_COV = "quat+gyro=angvel:body+cov:body@ned"
IMU_COV_ROS = "quat+gyro=angvel:body+cov:body@ros"


def bad_imu_batch() -> np.ndarray:
    good = [1, 0, 0, 0, 1, 2, 3, *np.eye(3).ravel()]
    asymmetric = [1, 0, 0, 0, 1, 2, 3, 1, 0.5, 0, 0, 1, 0, 0, 0, 1]
    indefinite = [1, 0, 0, 0, 1, 2, 3, *np.diag([1, 1, -0.5]).ravel()]
    non_finite = [1, 0, 0, 0, 1, np.nan, 3, *np.eye(3).ravel()]
    rows = np.array([good, asymmetric, good, indefinite, non_finite, good], dtype=float)
    rows[[0, 2, 5], 4:7] = [[0.1, 0.2, 0.3], [-1, 0, 1], [5, 6, 7]]
    return rows


def check_bad_imu_result(values: np.ndarray, errors) -> None:
    assert [(e.index, e.code) for e in errors] == [
        (1, "SAMPLE_ERROR_CODE_COVARIANCE_NOT_SYMMETRIC"),
        (3, "SAMPLE_ERROR_CODE_COVARIANCE_NOT_POSITIVE_SEMIDEFINITE"),
        (4, "SAMPLE_ERROR_CODE_NON_FINITE"),
    ]
    assert "cov1 is not symmetric" in errors[0].message and "cov1.xy" in errors[0].message
    assert "positive semi-definite" in errors[1].message and "-0.5" in errors[1].message
    assert "value 5 (gyro.y)" in errors[2].message  # its index in the whole record
    assert np.isnan(values[[1, 3, 4]]).all()  # the whole sample
    rows = bad_imu_batch()
    _, c_b = axis_changes("ned", "ros")
    good = [0, 2, 5]
    np.testing.assert_allclose(values[good, 4:7], apply(c_b, rows[good, 4:7]), atol=TIGHT)
    np.testing.assert_allclose(values[good, 7:].reshape(3, 3, 3), np.eye(3)[None].repeat(3, 0),
                               atol=TIGHT)


def test_bad_samples_get_codes_and_neighbours_convert(client: orient.Client) -> None:
    rows = bad_imu_batch()
    r = client.convert_records(rows, IMU_COV, IMU_COV_ROS, on_error="nan")
    check_bad_imu_result(r.values, r.errors)
    np.testing.assert_array_equal(r.good, [True, False, True, False, False, True])
    with pytest.raises(orient.BadSamplesError) as raised:
        client.convert_records(rows, IMU_COV, IMU_COV_ROS)
    assert len(raised.value.errors) == 3 and raised.value.result is not None
    assert np.isnan(raised.value.result.items["cov1"][1]).all()
    with pytest.raises(orient.BadSamplesError, match="3 sample"):
        client.convert(rows, IMU_COV, IMU_COV_ROS)


def test_bad_samples_in_a_stream_keep_it_open(client: orient.Client) -> None:
    rows = bad_imu_batch()
    results = list(client.stream([rows, rows[:1]], IMU_COV, IMU_COV_ROS))
    check_bad_imu_result(results[0].values, results[0].errors)
    assert results[1].ok
    assert results[-1].summary.errors_by_code == {
        "SAMPLE_ERROR_CODE_NON_FINITE": 1,
        "SAMPLE_ERROR_CODE_COVARIANCE_NOT_SYMMETRIC": 1,
        "SAMPLE_ERROR_CODE_COVARIANCE_NOT_POSITIVE_SEMIDEFINITE": 1,
    }


# Streams -------------------------------------------------------------------------------------

def test_stream_of_records_matches_convert_bit_for_bit(client: orient.Client) -> None:
    # The stream's byte route (packed values read as bytes) must cut records like Convert.
    imu = px4_imu(1000, SEED + 7)
    rows = np.hstack([imu["orientation"], imu["gyro"], imu["accel"]])
    to = "quat+gyro=angvel:body+accel=vec:world@ros"
    want = client.convert(rows, PX4, to)
    rng = np.random.default_rng(SEED + 8)
    cuts = np.sort(rng.choice(np.arange(1, 1000), 12, replace=False))
    results = list(client.stream(np.split(rows, cuts), PX4, to))
    np.testing.assert_array_equal(np.concatenate([r.values for r in results]), want)
    for r in results:
        assert [i.label for i in r.output_items] == ["orientation", "gyro", "accel"]
        assert r.items["accel"].shape == (r.values.shape[0], 3)
    assert results[0].conversion is not None and results[1].conversion is None


def test_stream_items_follow_a_spec_change(client: orient.Client) -> None:
    rows = np.array([[1, 0, 0, 0, 1, 2, 3]], dtype=float)
    batches = [rows, orient.Batch(rows, to_spec="ypr:deg+v=vec:world@ros"), rows]
    results = list(client.stream(batches, "quat+vec:world@ned", "quat+vec:world@ros"))
    np.testing.assert_array_equal(results[0].items["vec1"], [[2, 1, -3]])
    assert list(results[1].items) == ["orientation", "v"] == list(results[2].items)
    np.testing.assert_array_equal(results[2].items["v"], [[2, 1, -3]])
    np.testing.assert_array_equal(results[2].items[0], [[90, 0, 0]])


def test_continuous_stream_keeps_the_orientation_sign_and_leaves_items(
        client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 9)
    n = 300
    # A smooth path a turn and a half about one axis (so its canonical form must flip sign),
    # each quaternion given with a random sign.
    half = np.linspace(0, 1.5 * math.pi, n)[:, None]
    q = np.hstack([np.cos(half), np.sin(half) * np.array([0.6, 0.0, 0.8])])
    q *= rng.choice([-1.0, 1.0], size=(n, 1))
    rows = np.hstack([q, rng.normal(size=(n, 3)), rng.normal(size=(n, 3))])
    to = "quat+gyro=angvel:body+accel=vec:world@ros"
    plain = np.concatenate([r.values for r in client.stream(np.split(rows, 5), PX4, to)])
    cont = np.concatenate([r.values for r in client.stream(np.split(rows, 5), PX4, to,
                                                           continuous=True)])
    dots = np.sum(cont[1:, :4] * cont[:-1, :4], axis=1)
    assert (dots > 0).all()
    assert (np.sum(plain[1:, :4] * plain[:-1, :4], axis=1) < 0).any()  # the test can fail
    assert_rotations_equal(cont[:, :4], rotation(plain[:, :4]))
    np.testing.assert_array_equal(cont[:, 4:], plain[:, 4:])  # items: continuity not applied


def test_resampled_stream_interpolates_items_then_converts(client: orient.Client) -> None:
    rng = np.random.default_rng(SEED + 10)
    n = 40
    t_ns = np.cumsum(rng.integers(5_000_000, 15_000_000, n)).astype(np.int64)
    q = random_unit_quaternions(rng, 1)[0]
    quats = [q]
    for _ in range(n - 1):  # small steps, so that the shorter arc is unambiguous
        step = np.concatenate([[1.0], rng.normal(0, 0.1, 3)])
        w1, v1, w2, v2 = quats[-1][0], quats[-1][1:], step[0], step[1:]
        nxt = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
        quats.append(nxt / np.linalg.norm(nxt))
    quats = np.array(quats)
    gyro, accel = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    rows = np.hstack([quats, gyro, accel])
    to = "quat+gyro=angvel:body+accel=vec:world@ros"
    batches = [orient.Batch(rows[i:i + 7], timestamps_ns=t_ns[i:i + 7]) for i in range(0, n, 7)]
    results = list(client.stream(batches, PX4, to, resample_hz=100.0))
    times = np.concatenate([r.timestamps_ns for r in results])
    out = np.concatenate([r.values for r in results])
    assert len(times) > 10 and (times % 10_000_000 == 0).all()
    c_w, c_b = axis_changes("ned", "ros")
    for t, got in zip(times, out):
        i = int(np.searchsorted(t_ns, t, side="right")) - 1
        if t_ns[i] == t:
            u, j = 0.0, i
        else:
            j = i + 1
            u = (t - t_ns[i]) / (t_ns[j] - t_ns[i])
        r_a = rotation(slerp(quats[i], quats[j], u))
        r_b = c_w @ r_a @ c_b.T
        assert_rotations_equal(got[None, :4], r_b[None])
        lerp = lambda a: (1 - u) * a[i] + u * a[j]  # noqa: E731
        np.testing.assert_allclose(got[4:7], c_b @ lerp(gyro), atol=1e-12)
        np.testing.assert_allclose(got[7:10], r_b @ c_b @ lerp(accel), atol=1e-11)


# Input as items, and its errors ---------------------------------------------------------------

def test_items_given_by_label_or_index_assemble_the_rows(client: orient.Client) -> None:
    imu = px4_imu(10, SEED + 11)
    rows = np.hstack([imu["orientation"], imu["gyro"], imu["accel"]])
    want = client.convert(rows, PX4, ROS_IMU)
    by_index = {0: imu["orientation"], 1: imu["gyro"], -1: imu["accel"]}
    np.testing.assert_array_equal(client.convert(imu, PX4, ROS_IMU), want)
    np.testing.assert_array_equal(client.convert(by_index, PX4, ROS_IMU), want)
    results = list(client.stream([imu, rows], PX4, ROS_IMU))
    np.testing.assert_array_equal(results[0].values, want)
    np.testing.assert_array_equal(results[1].values, want)
    # A covariance as (N, 3, 3) or as (N, 9).
    s = random_spd(np.random.default_rng(SEED), 10, 3)
    a = client.convert({0: imu["orientation"], 1: imu["gyro"], 2: s}, IMU_COV, IMU_COV_ROS)
    b = client.convert({0: imu["orientation"], 1: imu["gyro"], 2: s.reshape(10, 9)}, IMU_COV,
                       IMU_COV_ROS)
    np.testing.assert_array_equal(a, b)


def test_conversion_reports_the_layout_and_is_cached(client: orient.Client) -> None:
    info = client.conversion(PX4, ROS_IMU)
    assert info.input_width == info.output_width == 10
    assert [(i.label, i.kind, i.offset, i.width) for i in info.input_items] == [
        ("orientation", "orientation", 0, 4), ("gyro", "angvel", 4, 3), ("accel", "vec", 7, 3)]
    assert client.conversion(PX4, ROS_IMU) is info


@pytest.mark.parametrize("parts, message", [
    ({"orientation": [1, 0, 0, 0], "gyro": [0, 0, 0], "acc": [0, 0, 0]},
     "no item 'acc' in the spec (its items: orientation, gyro, accel)"),
    ({"orientation": [1, 0, 0, 0], "gyro": [0, 0, 0]}, "missing item(s) accel"),
    ({"orientation": [1, 0, 0, 0], "gyro": [0, 0, 0], "accel": [0, 0, 0], 1: [0, 0, 0]},
     "item 'gyro' is given twice"),
    ({"orientation": [1, 0, 0, 0], "gyro": [0, 0], "accel": [0, 0, 0]},
     "item 'gyro' (angvel) has shape (2,)"),
    ({"orientation": [[1, 0, 0, 0]] * 2, "gyro": [[0, 0, 0]] * 3, "accel": [[0, 0, 0]] * 2},
     "different sample counts (orientation: 2, gyro: 3, accel: 2)"),
    ({"orientation": [1, 0, 0, 0], "gyro": [[0, 0, 0]], "accel": [0, 0, 0]},
     "different sample counts (orientation: one sample, gyro: 1"),
    ({"orientation": [1, 0, 0, 0], "gyro": "fast", "accel": [0, 0, 0]},
     "item 'gyro': not an array of numbers"),
])
def test_items_that_do_not_fit_the_spec_are_rejected(client: orient.Client, parts,
                                                     message: str) -> None:
    with pytest.raises(orient.InvalidArgumentError) as raised:
        client.convert_records(parts, PX4, ROS_IMU)
    assert message in raised.value.message


@pytest.mark.parametrize("src, dst, message", [
    (PX4, "quat+gyro=angvel:body@ros", "list 2 and 1 items after the orientation"),
    ("quat+vec:body@ned", "quat+angvel:body@ros", "differ at item 2: vec1 (vec:body) in from"),
    ("vec:body@ned", "vec:world@ros", "no orientation to do it by"),
])
def test_mismatched_items_are_invalid_argument_naming_both_specs(
        client: orient.Client, src: str, dst: str, message: str) -> None:
    calls = [
        lambda: client.convert(np.zeros((1, 10)), src, dst),
        lambda: client.convert_records(np.zeros((1, 10)), src, dst),
        lambda: client.conversion(src, dst),
        lambda: list(client.stream([np.zeros((1, 10))], src, dst)),
    ]
    for call in calls:
        with pytest.raises(orient.InvalidArgumentError) as raised:
            call()
        assert message in raised.value.message
        assert f"'{src}'" in raised.value.message and f"'{dst}'" in raised.value.message


def test_a_covariance_must_follow_a_vector_in_the_same_axes(client: orient.Client) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="covariance of the item just before"):
        client.conversion("quat+vec:body+cov:world@ned", "quat+vec:body+cov:world@ros")


def test_describe_lists_the_item_kinds(client: orient.Client) -> None:
    d = client.describe()
    kinds = {k.name: k for k in d.item_kinds}
    assert set(kinds) == {"vec", "angvel", "cov", "cov6"}
    assert [kinds[k].value_count for k in ("vec", "angvel", "cov", "cov6")] == [3, 3, 9, 36]
    assert kinds["angvel"].axial and not kinds["vec"].axial
    assert d.tolerances.covariance_tolerance == 1e-6
