"""Errors of the orient package: the status table, real failures, and lost answers."""

from __future__ import annotations

import grpc
import numpy as np
import pytest

import orient
from orient import errors


@pytest.mark.parametrize(
    "code, cls, builtin",
    [
        (grpc.StatusCode.INVALID_ARGUMENT, orient.InvalidArgumentError, ValueError),
        (grpc.StatusCode.NOT_FOUND, orient.NotFoundError, LookupError),
        (grpc.StatusCode.DEADLINE_EXCEEDED, orient.DeadlineExceededError, TimeoutError),
        (grpc.StatusCode.UNAVAILABLE, orient.UnavailableError, ConnectionError),
        (grpc.StatusCode.UNAUTHENTICATED, orient.UnauthenticatedError, PermissionError),
        (grpc.StatusCode.RESOURCE_EXHAUSTED, orient.ResourceExhaustedError, orient.OrientError),
        (grpc.StatusCode.CANCELLED, orient.CancelledError, orient.OrientError),
        (grpc.StatusCode.DATA_LOSS, orient.DataLossError, orient.OrientError),
        (grpc.StatusCode.INTERNAL, orient.InternalError, orient.OrientError),
    ],
)
def test_each_code_has_its_class(code, cls, builtin) -> None:
    e = errors.error_for(code, "what happened")
    assert type(e) is cls
    assert isinstance(e, orient.OrientError) and isinstance(e, builtin)
    assert e.code is code and e.message == "what happened"
    assert str(e) == f"{code.name}: what happened"


def test_other_codes_are_plain_orient_errors() -> None:
    for code in (grpc.StatusCode.UNKNOWN, grpc.StatusCode.PERMISSION_DENIED,
                 grpc.StatusCode.UNIMPLEMENTED):
        e = errors.error_for(code, "x")
        assert type(e) is orient.OrientError and e.code is code


def test_no_server_is_unavailable() -> None:
    with orient.Client("127.0.0.1:1", timeout=10) as c:
        with pytest.raises(orient.UnavailableError) as e:
            c.describe()
        assert e.value.code is grpc.StatusCode.UNAVAILABLE
        with pytest.raises(orient.UnavailableError):
            list(c.stream([[[1, 0, 0, 0]]], "quat", "rpy", timeout=10))


def test_deadline_exceeded(orientd: str) -> None:
    with orient.Client(orientd, timeout=1e-6) as c:
        with pytest.raises(orient.DeadlineExceededError) as e:
            c.describe()
    assert e.value.code is grpc.StatusCode.DEADLINE_EXCEEDED


def test_too_large_a_batch_is_refused(orientd: str) -> None:
    with orient.Client(orientd, batch_size=10**6) as c:
        limit = c.describe().limits.max_batch_samples
        with pytest.raises(orient.OrientError) as e:
            c.convert(np.tile([1.0, 0, 0, 0], (limit + 1, 1)), "quat", "rpy")
    assert e.value.code in (grpc.StatusCode.INVALID_ARGUMENT, grpc.StatusCode.RESOURCE_EXHAUSTED)


# Nothing lost silently: a fake server that misbehaves on purpose.

def _stream_ten(address: str):
    with orient.Client(address, timeout=30) as c:
        got = []
        with pytest.raises(orient.DataLossError) as e:
            for r in c.stream(([[1.0, 0, 0, 0]] for _ in range(10)), "quat", "quat", timeout=30):
                got.append(r.sequence)
        return got, e.value


def test_honest_fake_loses_nothing(fake_server) -> None:
    with orient.Client(fake_server("none"), timeout=30) as c:
        results = list(c.stream(([[1.0, 0, 0, 0]] for _ in range(10)), "quat", "quat"))
    assert [r.sequence for r in results] == list(range(1, 11))


def test_dropped_answer_is_data_loss(fake_server) -> None:
    got, e = _stream_ten(fake_server("drop"))
    assert got == [1, 2]
    assert e.code is grpc.StatusCode.DATA_LOSS
    assert "got the answer to batch 4, but batch 3 is next" in e.message


def test_reordered_answers_are_data_loss(fake_server) -> None:
    got, e = _stream_ten(fake_server("swap"))
    assert got == [1, 2]
    assert "batch 3 is next" in e.message


def test_stream_ending_early_is_data_loss(fake_server) -> None:
    got, e = _stream_ten(fake_server("end"))
    assert got == [1, 2, 3]
    assert "unanswered" in e.message


def test_short_answer_is_data_loss(fake_server) -> None:
    got, e = _stream_ten(fake_server("short"))
    assert got == [1, 2]
    assert "holds 0 samples" in e.message


def test_short_unary_answer_is_data_loss(fake_server) -> None:
    with orient.Client(fake_server("short"), timeout=30) as c:
        with pytest.raises(orient.DataLossError, match="answered 1 samples for 2 sent"):
            c.convert([[1, 0, 0, 0], [1, 0, 0, 0]], "quat", "quat")
