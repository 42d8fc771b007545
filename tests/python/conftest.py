"""Fixtures of the orient Python tests: the real orientd on a free loopback port, a client,
and a misbehaving fake server for the loss checks.

Run by ctest (tests/python/CMakeLists.txt), or by hand after `make build`:

    PYTHONPATH=build/python ORIENTD=build/bin/orientd /usr/bin/python3 -m pytest tests/python
"""

from __future__ import annotations

import os
import pathlib
from concurrent import futures
from typing import Iterator

import grpc
import pytest

import orient
from orient._proto import convert_pb2, orient_service_pb2_grpc
# The harness needs no orient module of its own (tests/reflection uses it without the package).
from orientd_process import ORIENTD, REPO, Orientd, scrape  # noqa: F401 (re-exported)

EXAMPLES = pathlib.Path(
    os.environ.get("ORIENT_EXAMPLES") or REPO / "client" / "python" / "examples"
)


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
