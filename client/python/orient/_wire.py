"""numpy ⇄ orient.v1 messages: the one module where arrays become protobufs and back.

A batch on the wire is N samples packed into one ``repeated double`` (sample after sample, k
values each, in the spec's order); the client side holds them as an (N, k) float64 array.

The packed fields go between numpy and protobuf as bytes: a packed ``repeated double`` is the
array's little-endian bytes behind a tag and a length. Building it from ``ndarray.tolist()``
and reading it back through ``np.array(message.values)`` cost 30 µs and 55 µs per 1,024
values here, the byte route about 2 µs each (bench/python_stream.py measures the client).
"""

from __future__ import annotations

from typing import Any, List, Optional, Tuple

import numpy as np
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

from orient._proto import convert_pb2, spec_pb2
from orient.errors import invalid_argument
from orient.records import RecordItem
from orient.results import ConversionInfo, Gap, SampleError, StreamSummary

# The enum's names, e.g. SAMPLE_ERROR_CODE_NON_FINITE, from the generated descriptor.
_SAMPLE_ERROR_NAMES = convert_pb2.SampleErrorCode

# ItemKind as the spec text names it; the orientation has no kind on the wire.
_ITEM_KINDS = {
    spec_pb2.ITEM_KIND_UNSPECIFIED: "orientation",
    spec_pb2.ITEM_KIND_VECTOR: "vec",
    spec_pb2.ITEM_KIND_ANGULAR_VELOCITY: "angvel",
    spec_pb2.ITEM_KIND_COVARIANCE: "cov",
    spec_pb2.ITEM_KIND_COVARIANCE6: "cov6",
}


def spec(text: str) -> spec_pb2.Spec:
    """Returns the wire spec for a text spec such as ``"quat:xyzw@unity"``."""
    if not isinstance(text, str) or not text:
        raise invalid_argument(f"a spec must be a non-empty string, got {text!r}")
    return spec_pb2.Spec(text=text)


def as_samples(values: object, what: str = "values") -> Tuple[np.ndarray, bool]:
    """Returns ``values`` as a C-contiguous (N, k) float64 array, and whether the input was a
    single sample (1-D), which callers return as 1-D again.

    Raises InvalidArgumentError for arrays of another rank or non-numeric content.
    """
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise invalid_argument(f"{what}: not an array of numbers ({e})") from None
    single = array.ndim == 1
    if single:
        array = array.reshape(1, -1)
    if array.ndim != 2:
        raise invalid_argument(
            f"{what}: expected shape (N, k) or (k,), got shape {array.shape}"
        )
    return np.ascontiguousarray(array), single


def as_timestamps(timestamps: Optional[object], n: int) -> Optional[np.ndarray]:
    """Returns the timestamps as an int64 array of n, or None. Raises InvalidArgumentError if
    their count is not n."""
    if timestamps is None:
        return None
    t = np.asarray(timestamps)
    if t.ndim != 1 or t.shape[0] != n:
        raise invalid_argument(
            f"timestamps_ns: expected {n} timestamps (one per sample), got shape {t.shape}"
        )
    if not np.issubdtype(t.dtype, np.integer):
        raise invalid_argument(
            f"timestamps_ns: expected integers (nanoseconds), got dtype {t.dtype}"
        )
    return t.astype(np.int64, copy=False)


# Field numbers of orient.v1 messages (convert.proto) read or written as bytes below.
_SAMPLE_BATCH_VALUES = 1
_BATCH_RESULT_VALUES = 2
_BATCH_RESULT_GIMBAL_LOCK = 3
_STREAM_RESPONSE_RESULT = 3
_CONVERT_RESPONSE_RESULT = 2
_LENGTH_DELIMITED = 2


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        low, n = n & 0x7F, n >> 7
        if not n:
            out.append(low)
            return bytes(out)
        out.append(low | 0x80)


def _packed_views() -> Tuple[Any, Any, Any]:
    """Message classes that read a serialized BatchResult's (and ConvertStreamResponse's and
    ConvertResponse's result's) packed values and gimbal_lock as the bytes they are: a packed
    field and a bytes field share the wire type, and protobuf's C parser finds them where a
    Python scan of the fields cost 2–3 µs a result. Built in a private pool."""
    fdp = descriptor_pb2.FieldDescriptorProto
    file_proto = descriptor_pb2.FileDescriptorProto(
        name="orient_client_views.proto", package="orient_client_views", syntax="proto3"
    )
    result = file_proto.message_type.add(name="BatchResultPacked")
    for name, number in (("values", _BATCH_RESULT_VALUES),
                         ("gimbal_lock", _BATCH_RESULT_GIMBAL_LOCK)):
        result.field.add(name=name, number=number, type=fdp.TYPE_BYTES,
                         label=fdp.LABEL_OPTIONAL)
    names = ("ConvertStreamResponsePacked", "ConvertResponsePacked")
    for name, number in zip(names, (_STREAM_RESPONSE_RESULT, _CONVERT_RESPONSE_RESULT)):
        response = file_proto.message_type.add(name=name)
        response.field.add(name="result", number=number, type=fdp.TYPE_MESSAGE,
                           label=fdp.LABEL_OPTIONAL,
                           type_name=".orient_client_views.BatchResultPacked")
    pool = descriptor_pool.DescriptorPool()
    pool.Add(file_proto)
    factory = message_factory.MessageFactory(pool)
    return tuple(  # type: ignore[return-value]
        factory.GetPrototype(pool.FindMessageTypeByName(f"orient_client_views.{name}"))
        for name in ("BatchResultPacked",) + names
    )


_BatchResultPacked, _StreamResponsePacked, _ConvertResponsePacked = _packed_views()


def parse_stream_response(data: bytes) -> Tuple[convert_pb2.ConvertStreamResponse, Any]:
    """The deserializer of ConvertStream's responses: the message, and its result's packed
    fields as bytes (for result_arrays), read from the one serialized copy."""
    return (convert_pb2.ConvertStreamResponse.FromString(data),
            _StreamResponsePacked.FromString(data).result)


def parse_convert_response(data: bytes) -> Tuple[convert_pb2.ConvertResponse, Any]:
    """The deserializer of Convert's responses, as parse_stream_response."""
    return (convert_pb2.ConvertResponse.FromString(data),
            _ConvertResponsePacked.FromString(data).result)


_VALUES_TAG = _varint(_SAMPLE_BATCH_VALUES << 3 | _LENGTH_DELIMITED)


def fill_batch(
    batch: convert_pb2.SampleBatch, samples: np.ndarray, timestamps: Optional[np.ndarray]
) -> None:
    """Packs an (N, k) array (and N timestamps) into a SampleBatch."""
    raw = np.ascontiguousarray(samples, dtype="<f8").tobytes()
    if raw:
        batch.MergeFromString(_VALUES_TAG + _varint(len(raw)) + raw)
    if timestamps is not None:
        batch.timestamps_ns.extend(timestamps.tolist())  # varints: no byte route


def output_count(result: convert_pb2.BatchResult) -> int:
    """Returns the number of output rows: output_count, or N from a server that predates it."""
    return result.output_count or result.sample_count


def result_arrays(
    result: convert_pb2.BatchResult, m: int, packed: Optional[Any] = None,
    outputs: Optional[int] = None,
) -> Tuple[np.ndarray, np.ndarray]:
    """Returns the result's values as an (M, m) array (NaN rows for rejected samples) and its
    M gimbal-lock flags (all False when the output is not Euler angles). ``packed``: the
    result's packed fields from parse_stream_response or parse_convert_response, if the
    caller has them. ``outputs``: M, when the caller knows it (a stream that resamples or
    derives, where 0 outputs means none); else :func:`output_count`."""
    n = output_count(result) if outputs is None else outputs
    if packed is None:
        packed = _BatchResultPacked.FromString(result.SerializeToString())
    # A packed field may come in several chunks, of which a bytes field keeps the last: the
    # counts tell, and the slow route (which always works) takes any such result.
    values = np.frombuffer(packed.values, dtype="<f8").copy()
    flags = packed.gimbal_lock
    gimbal = np.frombuffer(flags, dtype="u1") != 0 if flags else None
    if values.size != len(result.values) or (
        gimbal.size if gimbal is not None else 0
    ) != len(result.gimbal_lock):
        values = np.array(result.values, dtype=np.float64)
        gimbal = np.array(result.gimbal_lock, dtype=bool)
    if gimbal is None or not gimbal.size:
        gimbal = np.zeros(n, dtype=bool)
    return (values.reshape(n, m) if n else np.empty((0, m))), gimbal


def result_timestamps(result: convert_pb2.BatchResult) -> Optional[np.ndarray]:
    """Returns the timestamps the batch carried, or None."""
    if len(result.timestamps_ns):
        return np.array(result.timestamps_ns, dtype=np.int64)
    return None


# DerivedStatus by wire number: the enum's names without the prefix, lowercase.
_DERIVED_STATUS_NAMES = {
    v.number: v.name[len("DERIVED_STATUS_"):].lower()
    for v in convert_pb2.DESCRIPTOR.enum_types_by_name["DerivedStatus"].values
}


def derived_status(result: convert_pb2.BatchResult) -> np.ndarray:
    """Returns the result's per-output DerivedStatus names ("centred", "one_sided",
    "unavailable"; a number newer than these stubs as its digits) as a numpy str array."""
    codes = result.derived_status
    return np.array(
        [_DERIVED_STATUS_NAMES.get(c, str(c)) for c in codes], dtype="<U11"
    )


def derives_items(to_spec: str) -> bool:
    """True if a canonical ``to`` spec (the server's ConversionInfo.to) has a derived item,
    e.g. ``"quat+angvel:body:derived"``: its outputs come one sample behind
    (docs/conventions.md §9)."""
    items = to_spec.split("@", 1)[0].split("+")[1:]
    return any("derived" in item.split(":") for item in items)


def sample_errors(result: convert_pb2.BatchResult, offset: int = 0) -> List[SampleError]:
    """Returns the result's rejected samples, their indices shifted by ``offset``."""
    if not len(result.errors):  # the usual case, without building an iterator
        return []
    return [
        SampleError(index=offset + e.index, code=_error_name(e.code), message=e.message)
        for e in result.errors
    ]


def gaps(response: convert_pb2.ConvertStreamResponse) -> List[Gap]:
    """Returns the gaps a stream response reports."""
    if not len(response.gaps):
        return []
    return [Gap(g.from_ns, g.to_ns, g.skipped_grid_points) for g in response.gaps]


def summary(response: convert_pb2.ConvertStreamResponse) -> Optional[StreamSummary]:
    """Returns a stream response's running totals (None from a server that predates them)."""
    if not response.HasField("summary"):
        return None
    s = response.summary
    by_code = s.errors_by_code
    return StreamSummary(
        samples_in=s.samples_in,
        samples_out=s.samples_out,
        errors=s.errors,
        errors_by_code={_error_name(c.code): c.count for c in by_code} if len(by_code) else {},
        gimbal_locked=s.gimbal_locked,
        gaps=s.gaps,
        skipped_grid_points=s.skipped_grid_points,
        covariances_not_provided=s.covariances_not_provided,
        derived_one_sided=s.derived_one_sided,
        derived_unavailable=s.derived_unavailable,
    )


#: Client.stream's resample_method values, by their wire enum.
RESAMPLE_METHODS = {
    "slerp": convert_pb2.RESAMPLE_METHOD_SLERP,
    "mean": convert_pb2.RESAMPLE_METHOD_MEAN,
}


def stream_options(
    continuous: bool, resample_hz: Optional[float], max_gap_s: Optional[float],
    max_gap_ns: Optional[int], resample_method: str = "slerp",
) -> Optional[convert_pb2.StreamOptions]:
    """Returns the wire StreamOptions for Client.stream's keywords, or None when all are off.
    Raises InvalidArgumentError for both max_gap_s and max_gap_ns, a non-integer max_gap_ns,
    or a resample_method other than "slerp" and "mean" ("mean" without resample_hz is the
    server's to refuse)."""
    method = RESAMPLE_METHODS.get(resample_method) if isinstance(resample_method, str) else None
    if method is None:
        raise invalid_argument(
            f"resample_method={resample_method!r} is not one of "
            + ", ".join(map(repr, RESAMPLE_METHODS))
        )
    if max_gap_s is not None and max_gap_ns is not None:
        raise invalid_argument("max_gap_s and max_gap_ns: give one or the other")
    gap = 0
    if max_gap_ns is not None:
        if isinstance(max_gap_ns, bool) or not isinstance(max_gap_ns, (int, np.integer)):
            raise invalid_argument(f"max_gap_ns {max_gap_ns!r}: expected an integer (ns)")
        gap = int(max_gap_ns)
    elif max_gap_s is not None:
        gap = int(round(float(max_gap_s) * 1e9))
        if max_gap_s < 0:
            gap = min(gap, -1)  # the server names the negative value
    mean = method == convert_pb2.RESAMPLE_METHOD_MEAN
    if not continuous and not resample_hz and gap == 0 and not mean:
        return None
    return convert_pb2.StreamOptions(
        continuous=bool(continuous), resample_hz=float(resample_hz or 0), max_gap_ns=gap,
        resample_method=method,
    )


def _error_name(code: int) -> str:
    try:
        return _SAMPLE_ERROR_NAMES.Name(code)
    except ValueError:  # a code newer than these stubs
        return str(code)


def record_items(items: Any, width: int) -> List[RecordItem]:
    """Returns a wire list of RecordItemInfo as RecordItems (docs/conventions.md §8); from a
    server that predates records (no items), one orientation item of the whole width."""
    if not len(items):
        return [RecordItem("orientation", "orientation", 0, width)] if width else []
    return [
        RecordItem(i.label, _ITEM_KINDS.get(i.kind, str(i.kind)), i.offset, i.width)
        for i in items
    ]


def conversion_info(info: convert_pb2.ConversionInfo) -> ConversionInfo:
    """Returns the dataclass for a wire ConversionInfo."""
    return ConversionInfo(
        from_spec=getattr(info, "from"),
        to_spec=info.to,
        input_width=info.input_width,
        output_width=info.output_width,
        input_names=list(info.input_value_names),
        output_names=list(info.output_value_names),
        input_items=record_items(info.input_items, info.input_width),
        output_items=record_items(info.output_items, info.output_width),
    )
