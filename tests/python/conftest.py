"""Fixtures of the orient Python tests: the real orientd on a free loopback port, a client,
and a misbehaving fake server for the loss checks.

Run by ctest (tests/python/CMakeLists.txt), or by hand after `make build`:

    PYTHONPATH=build/python ORIENTD=build/bin/orientd /usr/bin/python3 -m pytest tests/python
"""

from __future__ import annotations

import os
import pathlib
import select
import signal
import subprocess
import time
from concurrent import futures
import urllib.request
from typing import IO, Dict, Iterator, List, Optional

import grpc
import pytest

import orient
from orient._proto import convert_pb2, orient_service_pb2_grpc

REPO = pathlib.Path(__file__).resolve().parents[2]
ORIENTD = os.environ.get("ORIENTD") or str(REPO / "build" / "bin" / "orientd")
EXAMPLES = pathlib.Path(
    os.environ.get("ORIENT_EXAMPLES") or REPO / "client" / "python" / "examples"
)


class Orientd:
    """The real orientd, listening on 127.0.0.1 at a port the kernel picked."""

    def __init__(self, flags: Optional[List[str]] = None, timeout: float = 20.0,
                 stderr: Optional[IO[str]] = None) -> None:
        """``stderr``: a file for the server's logs (default: the test's own stderr)."""
        self._terminated = False
        self.process = subprocess.Popen(
            [ORIENTD, "--listen=127.0.0.1:0", "--worker_threads=2", "--shutdown_grace=2s"]
            + list(flags or []),
            stdout=subprocess.PIPE,
            stdin=subprocess.DEVNULL,
            stderr=stderr,
            text=True,
        )
        deadline = time.monotonic() + timeout
        prefix = "orientd listening on "
        line = self._read_line(deadline)
        if not line.startswith(prefix):
            self.stop()
            raise RuntimeError(f"{ORIENTD} did not print its address (got {line!r})")
        self.address = line[len(prefix):].strip()
        # With --metrics_listen, the next line is the metrics address.
        self.metrics_address: Optional[str] = None
        if any(f.startswith("--metrics_listen=") and f != "--metrics_listen=" for f in flags or []):
            prefix = "orientd metrics on "
            # Printed and flushed with the first line, so it is already buffered (select would
            # not see it): a plain readline.
            assert self.process.stdout is not None
            line = self.process.stdout.readline()
            if not line.startswith(prefix):
                self.stop()
                raise RuntimeError(f"{ORIENTD} did not print its metrics address (got {line!r})")
            self.metrics_address = line[len(prefix):].strip()

    def _read_line(self, deadline: float) -> str:
        line = ""
        assert self.process.stdout is not None
        while time.monotonic() < deadline and not line.endswith("\n"):
            ready, _, _ = select.select([self.process.stdout], [], [], 0.1)
            if ready:
                chunk = self.process.stdout.readline()
                if not chunk:
                    break
                line += chunk
        return line

    def metrics(self) -> Dict[str, float]:
        """Scrapes GET /metrics: every sample, by its name and labels as written
        (``orient_samples_total{method="Convert"}``)."""
        assert self.metrics_address, "start orientd with --metrics_listen=127.0.0.1:0"
        return scrape(self.metrics_address)

    def terminate(self) -> None:
        """SIGTERM without waiting (stop() then waits without a second signal, which would
        force an immediate exit): several servers shut down side by side."""
        if self.process.poll() is None and not self._terminated:
            self._terminated = True
            self.process.send_signal(signal.SIGTERM)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.terminate()
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=5)
        if self.process.stdout:
            self.process.stdout.close()


def scrape(address: str, timeout: float = 10.0) -> Dict[str, float]:
    """GET http://ADDRESS/metrics, parsed: {'name{labels}': value}, comments skipped."""
    # No proxy: the server is on loopback, whatever http_proxy says.
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    with opener.open(f"http://{address}/metrics", timeout=timeout) as response:
        assert response.status == 200
        assert response.headers.get("Content-Type", "").startswith("text/plain")
        text = response.read().decode()
    samples: Dict[str, float] = {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        key, value = line.rsplit(" ", 1)
        samples[key] = float(value)
    return samples


@pytest.fixture(scope="session")
def orientd() -> Iterator[str]:
    """The address of an orientd shared by the tests of one file."""
    server = Orientd()
    yield server.address
    server.stop()


@pytest.fixture
def client(orientd: str) -> Iterator[orient.Client]:
    with orient.Client(orientd, timeout=30) as c:
        yield c


class FakeService(orient_service_pb2_grpc.OrientServiceServicer):
    """Answers like an identity conversion quat -> quat, except for its fault: "drop" skips the
    answer to request 3, "swap" sends 4 before 3, "end" ends the stream OK on request 4,
    "short" answers request 3 with a sample too few; Convert's "short" does the same."""

    def __init__(self, fault: str) -> None:
        self.fault = fault

    @staticmethod
    def _answer(request: convert_pb2.ConvertStreamRequest, first: bool):
        response = convert_pb2.ConvertStreamResponse(sequence=request.sequence)
        if first:
            info = response.conversion
            setattr(info, "from", "quat")
            info.to = "quat"
            info.input_width = info.output_width = 4
            info.input_value_names.extend("wxyz")
            info.output_value_names.extend("wxyz")
        response.result.sample_count = len(request.batch.values) // 4
        response.result.values.extend(request.batch.values)
        response.result.timestamps_ns.extend(request.batch.timestamps_ns)
        return response

    def ConvertStream(self, request_iterator, context):  # noqa: N802 (gRPC's name)
        held = None
        for count, request in enumerate(request_iterator, start=1):
            response = self._answer(request, count == 1)
            if self.fault == "drop" and count == 3:
                continue
            if self.fault == "swap" and count == 3:
                held = response
                continue
            if self.fault == "swap" and count == 4:
                yield response
                response = held
            if self.fault == "end" and count == 4:
                return
            if self.fault == "short" and count == 3:
                response.result.sample_count -= 1
                del response.result.values[-4:]
            yield response

    def Convert(self, request, context):  # noqa: N802
        response = convert_pb2.ConvertResponse()
        info = response.conversion
        setattr(info, "from", "quat")
        info.to = "quat"
        info.input_width = info.output_width = 4
        n = len(request.batch.values) // 4
        if self.fault == "short":
            n -= 1
        response.result.sample_count = n
        response.result.values.extend(list(request.batch.values)[: n * 4])
        return response


@pytest.fixture
def fake_server():
    """Starts a FakeService with the given fault on 127.0.0.1; returns its address."""
    servers = []

    def start(fault: str) -> str:
        server = grpc.server(futures.ThreadPoolExecutor(max_workers=4))
        orient_service_pb2_grpc.add_OrientServiceServicer_to_server(FakeService(fault), server)
        port = server.add_insecure_port("127.0.0.1:0")
        server.start()
        servers.append(server)
        return f"127.0.0.1:{port}"

    yield start
    for server in servers:
        server.stop(grace=1).wait(timeout=5)
