"""orientd's logs from the real server: one key=value line per event on stderr, each stream's
start and end with its id and peer, and the shutdown events."""

from __future__ import annotations

import re
import shlex
import time
from typing import Dict, List

import numpy as np
import pytest

import orient
from conftest import Orientd

# logfmt as orient/server/log.h writes it: bare values, or quoted with \" and \\ escaped.
PAIR = re.compile(r'([a-z_]+)=("(?:[^"\\]|\\.)*"|[^ "]+)')


def parse(line: str) -> Dict[str, str]:
    """One log line as {key: value}; asserts the whole line is key=value pairs."""
    pairs = PAIR.findall(line)
    rebuilt = " ".join(f"{k}={v}" for k, v in pairs)
    assert rebuilt == line, f"not a key=value line: {line!r}"
    return {k: shlex.split(v)[0] if v.startswith('"') else v for k, v in pairs}


def events(path) -> List[Dict[str, str]]:
    return [parse(line) for line in path.read_text().splitlines()]


def test_every_line_is_key_value_and_streams_log_start_and_end(tmp_path):
    log = tmp_path / "orientd.log"
    with open(log, "w") as err:
        # Room for a slow machine between NOT_SERVING and the call that follows it.
        server = Orientd(["--shutdown_delay=5s", "--shutdown_grace=10s"], stderr=err)
        try:
            with orient.Client(server.address, timeout=30) as client:
                batches = [np.array([[1.0, 0, 0, 0]] * 3), np.array([[np.nan, 0, 0, 0]])]
                list(client.stream(batches, "quat@ned", "ypr:deg@ros", source_id="imu 3"))
                with pytest.raises(orient.InvalidArgumentError):
                    list(client.stream([np.array([[1.0, 0, 0, 0]])], "quat", "ypr:degs"))
                deadline = time.monotonic() + 10
                while log.read_text().count("event=stream_end") < 2:
                    assert time.monotonic() < deadline, log.read_text()
                    time.sleep(0.05)

                # SIGTERM with --shutdown_delay: NOT_SERVING at once, calls still answered.
                server.process.send_signal(15)
                deadline = time.monotonic() + 10
                while client.health() != "NOT_SERVING":
                    assert time.monotonic() < deadline, "health never turned NOT_SERVING"
                    time.sleep(0.02)
                assert client.convert([1, 0, 0, 0], "quat", "quat").tolist() == [1, 0, 0, 0]
            # Exits by itself (a second signal would force exit 1).
            assert server.process.wait(timeout=30) == 0
        finally:
            server.stop()
    lines = events(log)
    for e in lines:
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z", e["ts"]), e
        assert e["level"] in ("info", "warning", "error"), e
    names = [e["event"] for e in lines]
    # Start-up lines (open_files, security) come before "serving"; no call is served before it.
    assert "serving" in names and names[-1] == "stopped", names
    assert names.index("serving") < names.index("stream_start"), names
    assert "shutdown_start" in names

    starts = [e for e in lines if e["event"] == "stream_start"]
    ends = [e for e in lines if e["event"] == "stream_end"]
    assert len(starts) == len(ends) == 2
    good_start = next(e for e in starts if e.get("from") == "quat@ned")
    assert good_start["to"] == "ypr:deg@ros" and good_start["source_id"] == "imu 3"
    assert good_start["peer"].startswith("ipv4:127.0.0.1:")
    good_end = next(e for e in ends if e["stream"] == good_start["stream"])
    assert good_end["peer"] == good_start["peer"]
    assert (good_end["status"], good_end["samples"], good_end["errors"]) == ("OK", "4", "1")
    assert good_end["errors_non_finite"] == "1"
    assert float(good_end["duration_s"]) >= 0
    bad_end = next(e for e in ends if e["stream"] != good_start["stream"])
    assert bad_end["status"] == "INVALID_ARGUMENT"
    assert "degs" in bad_end["message"]
    shutdown = next(e for e in lines if e["event"] == "shutdown_start")
    assert (shutdown["signal"], shutdown["delay_s"]) == ("SIGTERM", "5")
