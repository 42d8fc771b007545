"""orientd as a systemd service, without a booted systemd (these machines' PID 1 is not):
readiness by the sd_notify protocol against a NOTIFY_SOCKET this test listens on, and
deploy/systemd's flags file and unit. (test_package.py verifies the unit as packaged and
installed, with systemd-analyze.)

Run by ctest (tests/package/CMakeLists.txt) with /usr/bin/python3.
"""

from __future__ import annotations

import os
import pathlib
import re
import select
import signal
import socket
import subprocess
import time
from typing import List, Optional

import grpc
import pytest

REPO = pathlib.Path(os.environ.get("ORIENT_REPO") or pathlib.Path(__file__).resolve().parents[2])
ORIENTD = os.environ.get("ORIENTD") or str(REPO / "build" / "bin" / "orientd")
FLAGS_FILE = REPO / "deploy" / "systemd" / "orientd.flags"
UNIT = REPO / "deploy" / "systemd" / "orientd.service.in"


def health_check(address: str) -> int:
    """grpc.health.v1 Check of the whole server: 1 SERVING, 2 NOT_SERVING. The two messages
    by hand (an empty request; a response holding field 1, the status)."""
    with grpc.insecure_channel(address) as channel:
        answer = channel.unary_unary("/grpc.health.v1.Health/Check")(b"", timeout=5)
    assert answer[:1] == b"\x08", answer
    return answer[1]


class NotifySocket:
    """A unix datagram socket standing in for systemd's: a path, or an abstract name."""

    def __init__(self, tmp_path: pathlib.Path, abstract: bool) -> None:
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        if abstract:
            name = f"orient-test-notify-{os.getpid()}-{time.monotonic_ns()}"
            self.sock.bind("\0" + name)
            self.env = "@" + name
        else:
            path = tmp_path / "notify.sock"
            self.sock.bind(str(path))
            self.env = str(path)

    def receive(self, timeout: float) -> Optional[str]:
        ready, _, _ = select.select([self.sock], [], [], timeout)
        return self.sock.recv(4096).decode() if ready else None

    def close(self) -> None:
        self.sock.close()


def start_orientd(flags: List[str], notify_socket: Optional[str]) -> subprocess.Popen:
    env = dict(os.environ)
    env.pop("NOTIFY_SOCKET", None)
    if notify_socket is not None:
        env["NOTIFY_SOCKET"] = notify_socket
    return subprocess.Popen([ORIENTD, "--listen=127.0.0.1:0", "--shutdown_grace=1s"] + flags,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def read_address(process: subprocess.Popen) -> str:
    assert process.stdout is not None
    line = process.stdout.readline()
    assert line.startswith("orientd listening on "), line
    return line.split()[-1]


@pytest.mark.parametrize("abstract", [False, True], ids=["path", "abstract"])
def test_ready_only_once_serving_then_stopping_on_sigterm(tmp_path, abstract):
    notify = NotifySocket(tmp_path, abstract)
    process = start_orientd([], notify.env)
    try:
        ready = notify.receive(timeout=20)
        assert ready is not None, "orientd sent no READY=1"
        # At READY=1 the server already serves: health answers at once.
        address = read_address(process)
        assert health_check(address) == 1
        assert ready.split("\n") == ["READY=1", f"STATUS=serving on {address}"]
        assert notify.receive(timeout=0.5) is None, "more than one message before SIGTERM"

        process.send_signal(signal.SIGTERM)
        stopping = notify.receive(timeout=10)
        assert stopping is not None and stopping.split("\n")[0] == "STOPPING=1", stopping
        assert process.wait(timeout=15) == 0
    finally:
        if process.poll() is None:
            process.kill()
        process.communicate(timeout=5)
        notify.close()


def test_a_notify_socket_nobody_listens_on_is_logged_and_orientd_serves(tmp_path):
    process = start_orientd([], str(tmp_path / "nobody.sock"))
    try:
        address = read_address(process)
        assert health_check(address) == 1
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=15)
        assert process.returncode == 0
        assert re.search(r"level=warning event=systemd_notify_failed state=\"READY=1\\n.*"
                         r"nobody\.sock': cannot send", stderr), stderr
    finally:
        if process.poll() is None:
            process.kill()


def flags_file_flags() -> List[str]:
    return [line.strip() for line in FLAGS_FILE.read_text().splitlines()
            if line.strip() and not line.strip().startswith("#")]


def test_flags_file_serves_loopback_and_orientd_takes_every_flag():
    flags = flags_file_flags()
    assert "--listen=127.0.0.1:50051" in flags
    # orientd exits 2 naming an unknown flag; a later --listen moves it to a free port.
    process = subprocess.Popen(
        [ORIENTD, f"--flagfile={FLAGS_FILE}", "--listen=127.0.0.1:0"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        address = read_address(process)
        assert health_check(address) == 1
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=30)
        assert process.returncode == 0, stderr
        assert "shutdown_grace_s=10" in stderr  # the file's value, not a default by accident
    finally:
        if process.poll() is None:
            process.kill()


def seconds(duration: str) -> float:
    """An Abseil or systemd duration as used here: 0, 500ms, 10s, 2m, 1h30m."""
    if duration == "0":
        return 0.0
    units = {"ms": 0.001, "s": 1, "m": 60, "min": 60, "h": 3600}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|min|s|m|h)", duration)
    assert parts and "".join(n + u for n, u in parts) == duration, duration
    return sum(float(n) * units[u] for n, u in parts)


def unit_settings() -> dict:
    settings: dict = {}
    for line in UNIT.read_text().splitlines():
        if "=" in line and not line.startswith("#"):
            key, value = line.split("=", 1)
            settings.setdefault(key.strip(), []).append(value.strip())
    return settings


def test_timeout_stop_outlasts_delay_grace_and_backstop():
    flags = dict(f[2:].split("=", 1) for f in flags_file_flags())
    stop = seconds(unit_settings()["TimeoutStopSec"][0])
    # orientd's own backstop cancels what is left 5 s after the grace; the metrics server's
    # threads take up to 2 s more to stop.
    needed = seconds(flags["shutdown_delay"]) + seconds(flags["shutdown_grace"]) + 5 + 2
    assert stop > needed, f"TimeoutStopSec={stop}s, orientd may need {needed}s to stop"


def test_unit_is_notify_unprivileged_and_hardened():
    s = unit_settings()
    assert s["Type"] == ["notify"] and s["NotifyAccess"] == ["main"]
    assert s["ExecStart"] == ["@ORIENT_BIN_DIR@/orientd --flagfile=@ORIENT_FLAGS_FILE@"]
    for key, value in [("DynamicUser", "yes"), ("NoNewPrivileges", "yes"),
                       ("ProtectSystem", "strict"), ("PrivateTmp", "yes"),
                       ("ProtectHome", "yes"), ("CapabilityBoundingSet", "")]:
        assert s.get(key) == [value], f"{key}={s.get(key)}"
    families = s["RestrictAddressFamilies"][0].split()
    assert "AF_UNIX" in families, "the notify socket is AF_UNIX"
    assert set(families) == {"AF_UNIX", "AF_INET", "AF_INET6"}
    assert s["KillSignal"] == ["SIGTERM"]
    assert s["RestartPreventExitStatus"] == ["2"], "bad flags (exit 2) must not restart-loop"
