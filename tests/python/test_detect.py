"""Client.detect (docs/conventions.md §10) through the real orientd, on real logs: the EuRoC
V1_02 flight (Vicon ground truth, IMU body to a z-up world, scalar first; its own IMU) and a
PX4 quadrotor flight (vehicle_attitude, FRD body to NED, scalar first; sensor_combined).

Each log is written again here into other conventions with scipy's Rotation (an oracle
independent of Orient: the rewrite follows what scipy says a spec means, and a converted
subsample checks that Orient reads the spec the same way), and detect must name the true
convention first, confidently. Where the data cannot decide — no attitude change, a few
samples, a gyroscope of another body — it must not answer confidently.

Runtime: every log is used whole except that the EuRoC ground truth is cut to the span its IMU
file covers (40 s of 83 s; the rest would pair with nothing).
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
from typing import Dict, List, Optional, Tuple

import grpc
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import orient
from orient.detect import REPRESENTATIONS
from orientd_process import Orientd

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "client" / "examples" / "data"
G = 9.80665
# The proper rotation taking ENU (x east, y north, z up) coordinates to NED ones, and back.
ENU_TO_NED = Rotation.from_matrix([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


@dataclasses.dataclass
class Log:
    """A real log: orientations (body to world), an IMU in the same body, times in ns."""

    rotation: Rotation
    orientation_ns: np.ndarray
    accel: np.ndarray
    gyro: np.ndarray
    imu_ns: np.ndarray
    up: str  # the world's up axis, as detect names it
    presets: List[str]  # a preset whose world has that up axis

    def wxyz(self, r: Optional[Rotation] = None) -> np.ndarray:
        return np.roll((r or self.rotation).as_quat(), 1, axis=1)


def _columns(path: pathlib.Path, columns: List[int]) -> Tuple[np.ndarray, np.ndarray]:
    """The first column as int64 (times, read as integers: float64 would lose the ns of an
    epoch time) and the given columns as float64."""
    times = np.loadtxt(path, delimiter=",", skiprows=1, usecols=0, dtype=np.int64)
    values = np.loadtxt(path, delimiter=",", skiprows=1, usecols=columns)
    return times, values


@pytest.fixture(scope="module")
def euroc() -> Log:
    gt_ns, q = _columns(DATA / "euroc_v102_gt.csv", [4, 5, 6, 7])  # q_RS w x y z
    imu_ns, imu = _columns(REPO / "tests" / "data" / "euroc_v102_imu.csv", [1, 2, 3, 4, 5, 6])
    keep = (gt_ns >= imu_ns[0]) & (gt_ns <= imu_ns[-1])
    return Log(Rotation.from_quat(np.roll(q[keep], -1, axis=1)), gt_ns[keep],
               accel=imu[:, 3:], gyro=imu[:, :3], imu_ns=imu_ns, up="+z", presets=["ros"])


@pytest.fixture(scope="module")
def px4() -> Log:
    att_us, q = _columns(DATA / "px4_x21_attitude.csv", [4, 5, 6, 7])  # q w x y z
    imu_us, imu = _columns(DATA / "px4_x21_sensor_combined.csv", [1, 2, 3, 4, 5, 6])
    return Log(Rotation.from_quat(np.roll(q, -1, axis=1)), att_us * 1000,
               accel=imu[:, 3:], gyro=imu[:, :3], imu_ns=imu_us * 1000, up="-z",
               presets=["ned"])


def write(r: Rotation, spec: str) -> np.ndarray:
    """The orientations R (body to world) written in ``spec``, as scipy reads that spec: its
    quaternions are scalar last, its uppercase Euler sequences intrinsic and lowercase
    extrinsic, as docs/conventions.md §2 says ours are."""
    words = spec.split(":")
    if "passive" in words:
        r = r.inv()
    deg = "deg" in words
    if words[0] == "quat":
        xyzw = r.as_quat()
        return xyzw if "xyzw" in words else np.roll(xyzw, 1, axis=1)
    if words[0] == "euler":
        return r.as_euler(words[1], degrees=deg)
    if words[0] == "matrix":
        m = r.as_matrix()
        return (m.transpose(0, 2, 1) if "colmajor" in words else m).reshape(-1, 9)
    if words[0] == "rotvec":
        return r.as_rotvec(degrees=deg)
    raise AssertionError(f"no writer for {spec}")


def spellings(candidate: orient.DetectCandidate) -> List[str]:
    return [candidate.spec] + candidate.equivalent


def summary(result: orient.DetectResult) -> str:
    """The verdict and the first candidates, for failure messages."""
    lines = [f"{result.verdict}: {result.reason}"]
    for c in result.candidates[:4]:
        lines.append(
            f"  {c.spec} {c.equivalent} up {c.world_up} score {c.score:.4g} residual "
            f"{c.residual_m_s2:.3g} g {c.gravity_m_s2:.3g} gyro {c.gyro_rms_rad_s}"
        )
    return "\n".join(lines)


def assert_orient_reads_it_as_scipy(client: orient.Client, log: Log, values: np.ndarray,
                                    spec: str, r: Rotation) -> None:
    """The rewrite means the same to Orient as to scipy, on a subsample (else the test, not
    detect, would be wrong)."""
    rows = slice(None, None, 97)
    back = client.convert(values[rows], spec, "quat")
    truth = log.wxyz(r)[rows]
    dot = np.abs(np.sum(back * truth, axis=1))
    np.testing.assert_allclose(dot, 1.0, atol=1e-9)


def detect(client: orient.Client, log: Log, values: np.ndarray, gyro: bool = True,
           **kwargs) -> orient.DetectResult:
    return client.detect(values, log.orientation_ns, log.accel, log.imu_ns,
                         log.gyro if gyro else None, **kwargs)


def assert_confident(result: orient.DetectResult, spec: str, up: str, preset: str) -> None:
    assert result.verdict == "confident", summary(result)
    best = result.best
    assert best is not None
    assert spec in spellings(best), summary(result)
    assert best.world_up == up, summary(result)
    assert preset in best.consistent_presets, summary(result)
    assert best.gravity_m_s2 == pytest.approx(G, abs=0.5), summary(result)
    assert best.gyro_rms_rad_s is not None and best.gyro_rms_rad_s < 0.2, summary(result)
    scores = [c.score for c in result.candidates]
    assert scores == sorted(scores)  # best first
    # No other candidate is another spelling of the true reading.
    assert all(spec not in spellings(c) for c in result.candidates[1:]), summary(result)


# (spec written, representation passed): scalar last, passive, Euler in several sequences
# (intrinsic, extrinsic, proper, degrees), matrices in both orders, rotation vectors.
BODY_REWRITES = [
    ("quat", "auto"),
    ("quat:xyzw", "auto"),
    ("quat:passive", "quat"),
    ("quat:xyzw:passive", "quat"),
    ("euler:ZYX:deg", "euler"),
    ("euler:zxy", "euler"),
    ("euler:YXZ:deg", "auto"),
    ("euler:xyz:deg", "euler"),
    ("euler:ZXZ", "euler"),
    ("matrix", "auto"),
    ("matrix:colmajor", "matrix"),
    ("rotvec", "auto"),
]


@pytest.mark.parametrize("spec,representation", BODY_REWRITES)
def test_euroc_in_another_convention_is_named_first(client, euroc, spec, representation):
    values = write(euroc.rotation, spec)
    assert_orient_reads_it_as_scipy(client, euroc, values, spec, euroc.rotation)
    result = detect(client, euroc, values, representation=representation)
    assert_confident(result, spec, "+z", "ros")
    assert result.orientation_samples == len(euroc.orientation_ns)
    assert result.imu_samples == len(euroc.imu_ns)
    assert result.pairs > 0.5 * len(euroc.imu_ns)
    assert result.readings_tried > 1


PX4_REWRITES = [
    ("quat", "auto"),
    ("quat:xyzw", "quat"),
    ("quat:passive", "auto"),
    ("euler:ZYX:deg", "euler"),
    ("euler:xyz", "euler"),
    ("matrix:colmajor", "auto"),
    ("rotvec:deg", "rotvec"),
]


@pytest.mark.parametrize("spec,representation", PX4_REWRITES)
def test_px4_in_another_convention_is_named_first(client, px4, spec, representation):
    values = write(px4.rotation, spec)
    assert_orient_reads_it_as_scipy(client, px4, values, spec, px4.rotation)
    result = detect(client, px4, values, representation=representation)
    assert_confident(result, spec, "-z", "ned")


def test_euroc_written_in_ned_has_its_up_axis_down(client, euroc):
    # A world rewrite: the orientations change, the IMU (the body) does not.
    r = ENU_TO_NED * euroc.rotation
    values = write(r, "quat")
    assert_orient_reads_it_as_scipy(client, euroc, values, "quat", r)
    assert_confident(detect(client, euroc, values), "quat", "-z", "ned")


def test_px4_written_in_enu_has_its_up_axis_up(client, px4):
    r = ENU_TO_NED.inv() * px4.rotation
    values = write(r, "quat:xyzw")
    assert_orient_reads_it_as_scipy(client, px4, values, "quat:xyzw", r)
    assert_confident(detect(client, px4, values), "quat:xyzw", "+z", "ros")


def test_no_attitude_change_is_insufficient(client, euroc):
    values = np.repeat(euroc.wxyz()[:1], len(euroc.orientation_ns), axis=0)
    result = detect(client, euroc, values)
    assert result.verdict == "insufficient", summary(result)
    assert result.attitude_range_rad == pytest.approx(0.0, abs=1e-9)


def test_twenty_samples_are_insufficient(client, euroc):
    n = 20
    end = euroc.orientation_ns[n - 1]
    imu = euroc.imu_ns <= end + 10_000_000
    result = client.detect(euroc.wxyz()[:n], euroc.orientation_ns[:n], euroc.accel[imu],
                           euroc.imu_ns[imu], euroc.gyro[imu])
    assert result.verdict == "insufficient", summary(result)
    assert result.orientation_samples == n


@pytest.mark.parametrize("representation", ["quat", "auto"])
@pytest.mark.parametrize("how", ["rotated 90 deg about x", "time-reversed"])
@pytest.mark.parametrize("name", ["euroc", "px4"])
def test_a_gyroscope_of_another_body_is_not_a_confident_answer(request, client, name, how,
                                                               representation):
    # The accelerometer still fits the true reading; the gyroscope fits none. A degenerate
    # reading may barely turn (axisangle:deg of a quaternion's values: at most 1°), but the
    # gyroscope says the body turns, so "insufficient" (the log barely turns) is wrong too.
    log = request.getfixturevalue(name)
    gyro = (Rotation.from_euler("x", 90, degrees=True).apply(log.gyro)
            if how.startswith("rotated") else log.gyro[::-1].copy())
    values = write(log.rotation, "quat:xyzw")
    result = client.detect(values, log.orientation_ns, log.accel, log.imu_ns, gyro,
                           representation=representation)
    assert result.verdict in ("no_fit", "ambiguous"), summary(result)


def test_batches_of_100_give_the_answer_of_one_batch(client, px4):
    values = write(px4.rotation, "euler:ZYX:deg")
    whole = detect(client, px4, values, batch_size=10**6)
    small = detect(client, px4, values, batch_size=100)
    assert small.to_dict() == whole.to_dict()
    assert whole.verdict == "confident", summary(whole)


def test_requests_interleave_the_two_streams_by_time(px4):
    # What Client.detect sends: options first only, at most batch_size samples a request,
    # each stream whole and in order, and the two advancing together in time.
    from orient import detect as wire

    values = px4.wxyz()
    log = wire.check_log(values, px4.orientation_ns, px4.accel, px4.imu_ns, px4.gyro,
                         "quat", "m_s2", 1, "rad", None)
    sent = list(wire.requests(log, 1000))
    assert [r.HasField("options") for r in sent] == [True] + [False] * (len(sent) - 1)
    assert sent[0].options.value_count == 4
    counts = [len(r.orientation.timestamps_ns) + len(r.imu.timestamps_ns) for r in sent]
    assert max(counts) == 1000 and sum(counts) == len(values) + len(px4.imu_ns)
    np.testing.assert_array_equal(
        np.concatenate([np.array(r.orientation.values) for r in sent]), values.ravel())
    np.testing.assert_array_equal(
        np.concatenate([np.array(r.imu.gyro) for r in sent]), px4.gyro.ravel())
    np.testing.assert_array_equal(
        np.concatenate([np.array(r.imu.timestamps_ns) for r in sent]), px4.imu_ns)
    for r in sent[1:-1]:  # every full request holds both kinds, over overlapping times
        o, i = np.array(r.orientation.timestamps_ns), np.array(r.imu.timestamps_ns)
        assert len(o) and len(i)
        assert abs(int(o[0]) - int(i[0])) < 100_000_000  # the logs' largest gaps: 76 ms
        assert abs(int(o[-1]) - int(i[-1])) < 100_000_000


def test_a_closed_client_refuses(orientd, euroc):
    c = orient.Client(orientd)
    c.close()
    with pytest.raises(orient.OrientError) as e:
        c.detect(**_good(euroc))
    assert e.value.code == grpc.StatusCode.FAILED_PRECONDITION


def test_units_and_sign_of_the_imu(client, euroc):
    values = write(euroc.rotation, "quat:xyzw")
    base = detect(client, euroc, values)
    assert base.verdict == "confident", summary(base)
    in_g = client.detect(values, euroc.orientation_ns, euroc.accel / G, euroc.imu_ns,
                         np.degrees(euroc.gyro), accel_unit="g", gyro_unit="deg")
    assert in_g.verdict == "confident", summary(in_g)
    assert in_g.best.spec == base.best.spec
    assert in_g.best.gravity_m_s2 == pytest.approx(base.best.gravity_m_s2, rel=1e-9)
    assert in_g.best.gyro_rms_rad_s == pytest.approx(base.best.gyro_rms_rad_s, rel=1e-9)
    # +g down at rest: told so, the same answer; not told, the opposite up axis.
    down = dict(orientation=values, orientation_times_ns=euroc.orientation_ns,
                accel=-euroc.accel, imu_times_ns=euroc.imu_ns, gyro=euroc.gyro)
    told = client.detect(**down, accel_sign=-1)
    assert told.to_dict() == base.to_dict()
    untold = client.detect(**down)
    assert untold.best.world_up == "-z", summary(untold)


def test_accelerometer_alone_is_never_confidently_wrong(client, euroc, px4):
    # A multirotor's specific force stays along its thrust axis, so without a gyroscope a
    # near-identity reading may explain it as well as the true one: then no confidence.
    for log, spec in ((euroc, "quat:xyzw"), (px4, "euler:ZYX:deg")):
        result = detect(client, log, write(log.rotation, spec), gyro=False)
        assert all(c.gyro_rms_rad_s is None for c in result.candidates)
        assert json.loads(result.to_json())["candidates"][0]["gyro_rms_rad_s"] is None
        if result.verdict == "confident":
            assert spec in spellings(result.best), summary(result)


def test_pair_tolerance_is_sent(client, euroc):
    values = write(euroc.rotation, "quat")
    tight = detect(client, euroc, values, pair_tolerance_ns=1_000_000)
    loose = detect(client, euroc, values)
    assert tight.pair_tolerance_ns == 1_000_000
    assert loose.pair_tolerance_ns == 10_000_000  # the server's default
    # EuRoC's IMU (5 ms) and ground truth (25 ms) share a clock: within 1 ms only the IMU
    # samples at a ground-truth instant pair.
    assert 0 < tight.pairs < loose.pairs


def test_result_as_json_has_the_cli_field_names(client, euroc):
    result = detect(client, euroc, write(euroc.rotation, "matrix:colmajor"))
    data = json.loads(result.to_json())
    # The names `orient detect --json` prints, in its order.
    assert list(data) == ["verdict", "reason", "candidates", "undetermined", "pairs",
                          "saturated", "rejected", "orientation_samples", "imu_samples",
                          "attitude_range_rad", "pair_tolerance_ns", "readings_tried"]
    assert data["verdict"] == result.verdict
    assert data["undetermined"] == result.undetermined and data["undetermined"]
    first = data["candidates"][0]
    assert list(first) == ["spec", "equivalent", "world_up", "consistent_presets", "score",
                           "residual_m_s2", "gravity_m_s2", "gyro_rms_rad_s", "notes"]
    assert first["spec"] == result.best.spec
    assert first["equivalent"] == result.best.equivalent
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.verdict = "no_fit"  # type: ignore[misc]


def test_the_representation_names_are_the_servers(client):
    described = {r.name for r in client.describe().representations}
    assert set(REPRESENTATIONS) - {"auto"} == described


def _good(euroc: Log) -> Dict[str, object]:
    n, m = 30, 100
    return dict(orientation=euroc.wxyz()[:n], orientation_times_ns=euroc.orientation_ns[:n],
                accel=euroc.accel[:m], imu_times_ns=euroc.imu_ns[:m], gyro=euroc.gyro[:m])


BAD_ARGUMENTS = [
    ("orientation", dict(orientation=np.zeros(4))),
    ("orientation", dict(orientation=[["a", "b", "c", "d"]] * 30)),
    ("orientation_times_ns", dict(orientation_times_ns=np.arange(30) * 1e7)),
    ("orientation_times_ns", dict(orientation_times_ns=np.arange(29))),
    ("orientation_times_ns", dict(orientation_times_ns=None)),
    ("accel", dict(accel=np.zeros((100, 2)))),
    ("imu_times_ns", dict(imu_times_ns=np.arange(99))),
    ("gyro", dict(gyro=np.zeros((99, 3)))),
    ("gyro", dict(gyro=np.zeros((100, 4)))),
    ("representation", dict(representation="quaternion")),
    ("accel_unit", dict(accel_unit="mps2")),
    ("accel_sign", dict(accel_sign=0)),
    ("accel_sign", dict(accel_sign=True)),
    ("gyro_unit", dict(gyro_unit="grad")),
    ("pair_tolerance_ns", dict(pair_tolerance_ns=-5)),
    ("pair_tolerance_ns", dict(pair_tolerance_ns=0.01)),
    ("batch_size", dict(batch_size=0)),
]


@pytest.mark.parametrize("name,change", BAD_ARGUMENTS, ids=[f"{n}-{i}" for i, (n, _) in
                                                           enumerate(BAD_ARGUMENTS)])
def test_bad_arguments_raise_value_error_naming_them(client, euroc, name, change):
    arguments = {**_good(euroc), **change}
    with pytest.raises(ValueError, match=name) as e:
        client.detect(**arguments)
    assert isinstance(e.value, orient.InvalidArgumentError)


def test_server_errors_carry_the_servers_message(client, euroc):
    arguments = _good(euroc)
    # Quaternions have 4 values, not 3: the server's check, not the client's.
    three = dict(arguments, orientation=np.zeros((30, 3)), representation="quat")
    with pytest.raises(orient.InvalidArgumentError) as e:
        client.detect(**three)
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert "3" in e.value.message and "4" in e.value.message, e.value.message
    # Times that go back are the server's to refuse, naming the field.
    times = np.array(arguments["imu_times_ns"])
    times[50] = times[10]
    with pytest.raises(orient.InvalidArgumentError) as e:
        client.detect(**dict(arguments, imu_times_ns=times))
    assert "imu.timestamps_ns" in e.value.message, e.value.message


def test_more_samples_than_the_server_takes_is_resource_exhausted(euroc):
    orientd = Orientd(["--max_detect_samples=50"])
    try:
        with orient.Client(orientd.address, timeout=30) as c:
            assert c.describe().limits.max_detect_samples == 50
            with pytest.raises(orient.ResourceExhaustedError) as e:
                c.detect(**_good(euroc))
            assert "max_detect_samples" in e.value.message
    finally:
        orientd.stop()
