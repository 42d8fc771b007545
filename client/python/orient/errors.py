"""Errors of the orient client: one exception class per gRPC status code.

Every error the client raises is an :class:`OrientError` carrying the gRPC status ``code`` and
the server's ``message`` (which names the offending word of a spec, or the counts of a
malformed batch). The one table :data:`_BY_CODE` maps each code to its class; codes without a
class of their own raise :class:`OrientError` itself.

>>> try:
...     client.convert([[1, 0, 0, 0]], "quat:deg", "rpy")
... except orient.InvalidArgumentError as e:
...     print(e.code.name, e.message)
INVALID_ARGUMENT from: spec 'quat:deg': option 'deg' does not apply to quat (it holds no angle)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Type

import grpc

if TYPE_CHECKING:  # results imports this module (through records): no import cycle at runtime
    from orient.results import RecordResult, SampleError

__all__ = [
    "OrientError",
    "InvalidArgumentError",
    "BadSamplesError",
    "NotFoundError",
    "DeadlineExceededError",
    "UnavailableError",
    "UnauthenticatedError",
    "ResourceExhaustedError",
    "CancelledError",
    "DataLossError",
    "InternalError",
    "from_rpc_error",
    "error_for",
    "invalid_argument",
]


class OrientError(Exception):
    """An error of an Orient call: the gRPC status ``code`` and the server's ``message``."""

    def __init__(self, code: grpc.StatusCode, message: str) -> None:
        super().__init__(f"{code.name}: {message}")
        #: The gRPC status code, e.g. ``grpc.StatusCode.INVALID_ARGUMENT``.
        self.code: grpc.StatusCode = code
        #: The message, as the server (or the client's own check) wrote it.
        self.message: str = message


class InvalidArgumentError(OrientError, ValueError):
    """A bad spec, a malformed batch (a value count that does not fit the spec), or input that
    the client rejected before sending it. The message names the offending word or counts."""


class BadSamplesError(InvalidArgumentError):
    """Raised by :meth:`orient.Client.convert` and :meth:`orient.Client.convert_records` when
    the server rejected some samples (NaN, a zero quaternion, a matrix that is not a rotation,
    a covariance that is not symmetric, …). ``errors`` lists each one with its row index in the
    input; ``values`` holds the whole result, with NaN rows where rejected; ``result`` is the
    :class:`orient.RecordResult` (``convert_records`` only, else None)."""

    def __init__(
        self,
        errors: Sequence[SampleError],
        values: "object" = None,
        result: Optional[RecordResult] = None,
    ) -> None:
        first = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        super().__init__(
            grpc.StatusCode.INVALID_ARGUMENT,
            f"{len(errors)} sample(s) rejected; row {first.index}: {first.message}{more}",
        )
        #: Every rejected sample, in row order.
        self.errors: List[SampleError] = list(errors)
        #: The converted values, shape (N, m), NaN in the rejected rows.
        self.values = values
        #: The whole result with its items (from convert_records), or None.
        self.result = result


class NotFoundError(OrientError, LookupError):
    """The server does not know what was asked for (e.g. a health check of an unknown
    service)."""


class DeadlineExceededError(OrientError, TimeoutError):
    """The call's deadline (the client's ``timeout``) passed before the server answered."""


class UnavailableError(OrientError, ConnectionError):
    """No server answered at the target, or the server is shutting down. Retry elsewhere."""


class UnauthenticatedError(OrientError, PermissionError):
    """The server requires a bearer token (orientd ``--auth_token_file``) and the call carried
    none, or one it does not accept: pass ``token=`` to :class:`orient.Client`."""


class ResourceExhaustedError(OrientError):
    """A message was larger than the server's or the client's limit (``max_message_bytes``)."""


class CancelledError(OrientError):
    """The call was cancelled (by the client closing a stream early, for instance)."""


class DataLossError(OrientError):
    """A stream ended without answering every batch sent, or answered them out of order: the
    results are incomplete, and the message says which batches are missing."""


class InternalError(OrientError):
    """The server broke its own contract (a bug): report it with the message."""


#: The one table from gRPC status codes to exception classes.
_BY_CODE: Dict[grpc.StatusCode, Type[OrientError]] = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.OUT_OF_RANGE: InvalidArgumentError,
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
    grpc.StatusCode.UNAUTHENTICATED: UnauthenticatedError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.CANCELLED: CancelledError,
    grpc.StatusCode.DATA_LOSS: DataLossError,
    grpc.StatusCode.INTERNAL: InternalError,
}


def error_for(code: grpc.StatusCode, message: str) -> OrientError:
    """Returns the exception for ``code`` (from the table) with ``message``."""
    return _BY_CODE.get(code, OrientError)(code, message)


def from_rpc_error(error: grpc.RpcError) -> OrientError:
    """Returns the :class:`OrientError` for a failed gRPC call."""
    code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
    details = error.details() if hasattr(error, "details") else str(error)
    return error_for(code or grpc.StatusCode.UNKNOWN, details or "")


def invalid_argument(message: str) -> InvalidArgumentError:
    """Returns an InvalidArgumentError for input the client rejects before sending it."""
    return InvalidArgumentError(grpc.StatusCode.INVALID_ARGUMENT, message)
