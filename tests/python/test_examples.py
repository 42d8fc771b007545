"""The game-stream sample (client/python/examples/game_stream.py) on short inputs."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES


def load_game_stream():
    spec = importlib.util.spec_from_file_location("game_stream", EXAMPLES / "game_stream.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("rate", [60.0, 72.0, 90.0])
def test_game_stream_into_ros_with_a_plot(orientd: str, tmp_path, rate: float) -> None:
    game_stream = load_game_stream()
    png = tmp_path / "plot.png"
    s = game_stream.run(orientd, rate_hz=rate, duration_s=2.0, output=str(png))
    assert s["samples"] == int(rate * 2)
    assert s["rejected"] == 0
    assert s["batches"] == -(-s["samples"] // s["batch_samples"])
    # Unity -> ROS: yaw_ros = 90 - yaw_unity, pitch equal, roll negated (all from the server).
    for axis, deviation in s["deviation_deg"].items():
        assert deviation < 1e-9, (axis, deviation)
    q = s["ros_quats"]
    assert q.shape == (s["samples"], 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14)
    assert (q[:, 3] >= 0).all()  # canonical: w >= 0 (x y z w order)
    # The position item: Unity (x east, y up, z north) -> ROS (east, north, up), exactly.
    p = s["ros_positions"]
    assert p.shape == (s["samples"], 3)
    assert s["position_deviation_m"] == 0.0
    np.testing.assert_array_equal(p, s["unity_positions"][:, [0, 2, 1]])
    assert 1.6 < p[:, 2].min() and p[:, 2].max() < 1.8  # eye height, up in ROS
    data = png.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10000


def test_game_stream_command_line(orientd: str, tmp_path) -> None:
    png = tmp_path / "game.png"
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "game_stream.py"), f"--server={orientd}",
         "--duration=1", "--rate=72", f"--output={png}"],
        capture_output=True, text=True, timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert "game stream: 72 samples at 72 Hz" in r.stdout
    assert "quat:xyzw+head=vec:world@unity -> quat:xyzw+head=vec:world@ros" in r.stdout
    assert "first position: unity" in r.stdout and "; position (x, z, y): 0 m" in r.stdout
    assert png.exists()


def test_game_stream_reports_an_unreachable_server(tmp_path) -> None:
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "game_stream.py"), "--server=127.0.0.1:1",
         "--duration=1", "--output="],
        capture_output=True, text=True, timeout=120,
    )
    assert r.returncode == 3
    assert "UNAVAILABLE" in r.stderr


def test_plot_continuity_unwraps_a_real_log(orientd: str, tmp_path) -> None:
    spec = importlib.util.spec_from_file_location("plot_continuity",
                                                  EXAMPLES / "plot_continuity.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    png = tmp_path / "continuity.png"
    s = module.run(orientd, output=str(png))
    assert png.stat().st_size > 10_000
    assert s["canonical_max_step_deg"] > 300  # the log's yaw wraps at ±180°
    assert s["continuous_max_step_deg"] < 30  # unwrapped
    assert s["continuous_yaw_range_deg"] > 360
