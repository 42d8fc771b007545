"""Orient: convert 3-D orientations between representations and frames, through orientd.

>>> import orient
>>> with orient.Client("127.0.0.1:50051") as client:
...     client.convert([[1, 0, 0, 0]], "quat@ned", "ypr:deg@ros")   # level, facing north
array([[90.,  0.,  0.]])

The public API: :class:`Client` (``convert``, ``convert_records``, ``conversion``, ``stream``,
``detect``, ``describe``, ``health``), the result types :class:`StreamResult` (with
:class:`Gap` and :class:`StreamSummary` for streams with ``continuous`` / ``resample_hz`` /
``max_gap_s``), :class:`RecordResult`, :class:`SampleError`, :class:`ConversionInfo`,
:class:`Batch`, a record's :class:`Items` by label or index and their :class:`RecordItem`
layout (docs/conventions.md §8), :class:`DetectResult` with its :class:`DetectCandidate`
(docs/conventions.md §10), and the errors, all :class:`OrientError` carrying the gRPC status
code and the server's message. Conventions: docs/conventions.md.
"""

from orient.client import Client
from orient.detect import DetectCandidate, DetectResult
from orient.errors import (
    BadSamplesError,
    CancelledError,
    DataLossError,
    DeadlineExceededError,
    InternalError,
    InvalidArgumentError,
    NotFoundError,
    OrientError,
    ResourceExhaustedError,
    UnauthenticatedError,
    UnavailableError,
)
from orient.records import Items, RecordItem
from orient.results import (
    Batch,
    ConversionInfo,
    Gap,
    RecordResult,
    SampleError,
    StreamResult,
    StreamSummary,
)

__version__ = "0.1.0"

__all__ = [
    "Client",
    "Batch",
    "ConversionInfo",
    "RecordResult",
    "Items",
    "RecordItem",
    "SampleError",
    "StreamResult",
    "StreamSummary",
    "Gap",
    "DetectResult",
    "DetectCandidate",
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
    "__version__",
]
