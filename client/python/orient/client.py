"""The Orient client: convert orientations through an orientd server.

>>> import orient
>>> with orient.Client("127.0.0.1:50051", timeout=5) as client:
...     client.convert([[1, 0, 0, 0]], "quat@ned", "ypr:deg@ros")
array([[90.,  0.,  0.]])

Specs are text, exactly as the docs and the CLI write them: ``REPR[:OPTION]...[@FRAME]``, e.g.
``"quat"`` (w x y z), ``"quat:xyzw@unity"``, ``"euler:ZYX:deg@ned"``, ``"rpy:deg@ros"``,
``"matrix:colmajor"``. An orientation is the rotation taking body coordinates to world
coordinates (docs/conventions.md). A spec may be a record, an orientation and items that change
frame with it, the frame once at the end (docs/conventions.md §8):
``"quat+gyro=angvel:body+accel=vec:body@ned"``; :meth:`Client.convert_records` returns its
items by name. The client never converts anything itself: every number comes from the server.
"""

from __future__ import annotations

import collections
import functools
import json
import os
import pathlib
from typing import (
    Any,
    Deque,
    Dict,
    Iterable,
    Iterator,
    List,
    Mapping,
    Optional,
    Tuple,
    Type,
    Union,
)

import grpc
import numpy as np
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from numpy.typing import ArrayLike

from orient import _wire
from orient import detect as _detect
from orient._proto import convert_pb2, describe_pb2, orient_service_pb2_grpc
from orient.detect import DetectResult
from orient.errors import (
    BadSamplesError,
    DataLossError,
    InternalError,
    error_for,
    from_rpc_error,
    invalid_argument,
)
from orient.records import RecordItem, assemble
from orient.results import Batch, ConversionInfo, RecordResult, SampleError, StreamResult

__all__ = ["Client"]

_HEALTH_CHECK = "/grpc.health.v1.Health/Check"
_CONVERT_STREAM_METHOD = "/orient.v1.OrientService/ConvertStream"
_CONVERT_METHOD = "/orient.v1.OrientService/Convert"

#: A PEM file: its path (str or os.PathLike), or its contents as bytes.
PemSource = Union[str, "os.PathLike[str]", bytes]

# gRPC's client-side load-balancing policies a Client can ask for (docs/deploy.md).
LB_POLICIES = ("pick_first", "round_robin")


class Client:
    """A connection to an orientd server, or to several.

    ``target`` is ``"HOST:PORT"`` (or any gRPC target, e.g. ``"dns:///orient:50051"``, or a
    list of addresses, ``"ipv4:10.0.0.1:50051,10.0.0.2:50051"``). ``lb`` is gRPC's
    load-balancing policy over the addresses the target resolves to: ``"pick_first"`` (gRPC's
    default: one server for every call) or ``"round_robin"`` (a connection to each; every call
    and every new stream goes to the next one that is connected and reports SERVING through
    gRPC health, so a server shutting down is skipped). A stream stays on the server it
    started on. ``timeout`` is the deadline in seconds of each unary call (:meth:`convert`
    chunk, :meth:`describe`, :meth:`health`, the whole of :meth:`detect`); None means no
    deadline. :meth:`convert` sends at most ``batch_size`` samples per call.

    Security (orientd ``--tls_cert``, ``--tls_client_ca``, ``--auth_token_file``):

    - ``tls_ca``: the CA certificate(s) the server's certificate must chain to, as a path or
      as PEM bytes; the channel is then TLS. ``tls_cert`` and ``tls_key`` (both or neither):
      the client's certificate and key, for a server with mutual TLS (they imply TLS; without
      ``tls_ca`` the server is checked against gRPC's default roots). ``tls_server_name``: the
      name to check the server's certificate against instead of the target's host. Without
      any of them the channel is plaintext. A failed handshake (untrusted server, a client
      certificate refused, a plaintext server) raises :class:`UnavailableError` on the call.
    - ``token``: sent on every call as ``authorization: Bearer TOKEN``; a missing or wrong one
      raises :class:`UnauthenticatedError`. Over plaintext it is readable on the way: use TLS
      off loopback.

    The client is a context manager; :meth:`close` closes the channel. It is safe to use from
    several threads.
    """

    def __init__(
        self,
        target: str,
        *,
        timeout: Optional[float] = None,
        batch_size: int = 4096,
        max_message_bytes: int = 16 << 20,
        tls_ca: Optional[PemSource] = None,
        tls_cert: Optional[PemSource] = None,
        tls_key: Optional[PemSource] = None,
        tls_server_name: Optional[str] = None,
        token: Optional[str] = None,
        lb: str = "pick_first",
    ) -> None:
        if batch_size < 1:
            raise invalid_argument(f"batch_size={batch_size} must be at least 1")
        if lb not in LB_POLICIES:
            raise invalid_argument(f"lb={lb!r} is not one of {', '.join(map(repr, LB_POLICIES))}")
        if (tls_cert is None) != (tls_key is None):
            raise invalid_argument(
                "tls_cert and tls_key go together (a client certificate and its private key)"
            )
        tls = tls_ca is not None or tls_cert is not None
        if tls_server_name and not tls:
            raise invalid_argument("tls_server_name needs TLS (tls_ca or tls_cert)")
        self._metadata: Tuple[Tuple[str, str], ...] = ()
        if token is not None:
            if not token or any(not ("!" <= c <= "~") for c in token):
                raise invalid_argument(
                    "token must be non-empty printable ASCII without spaces or line breaks"
                )
            self._metadata = (("authorization", f"Bearer {token}"),)
        self._target = target
        self._lb = lb
        self._timeout = timeout
        self._batch_size = batch_size
        options: List[Tuple[str, Any]] = [
            ("grpc.max_send_message_length", max_message_bytes),
            ("grpc.max_receive_message_length", max_message_bytes),
            ("grpc.service_config", _service_config(lb)),
        ]
        if tls:
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_pem(tls_ca, "tls_ca"),
                private_key=_pem(tls_key, "tls_key"),
                certificate_chain=_pem(tls_cert, "tls_cert"),
            )
            if tls_server_name:
                options.append(("grpc.ssl_target_name_override", tls_server_name))
            self._channel = grpc.secure_channel(target, credentials, options=options)
        else:
            self._channel = grpc.insecure_channel(target, options=options)
        self._stub = orient_service_pb2_grpc.OrientServiceStub(self._channel)
        # ConvertStream with its responses read once into the message and the packed bytes.
        self._convert_stream = self._channel.stream_stream(
            _CONVERT_STREAM_METHOD,
            request_serializer=convert_pb2.ConvertStreamRequest.SerializeToString,
            response_deserializer=_wire.parse_stream_response,
        )
        # Convert likewise: the result's bytes without serializing it again.
        self._convert = self._channel.unary_unary(
            _CONVERT_METHOD,
            request_serializer=convert_pb2.ConvertRequest.SerializeToString,
            response_deserializer=_wire.parse_convert_response,
        )
        # conversion()'s answers, by (from, to) text.
        self._layouts: Dict[Tuple[str, str], ConversionInfo] = {}
        self._closed = False

    @property
    def target(self) -> str:
        """The server's address, as given."""
        return self._target

    def close(self) -> None:
        """Closes the channel; open streams are cancelled. Later calls raise OrientError
        (FAILED_PRECONDITION)."""
        self._closed = True
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"orient.Client({self._target!r}, timeout={self._timeout!r}, lb={self._lb!r})"

    # Unary calls ---------------------------------------------------------------------------

    def convert(
        self,
        values: Union[ArrayLike, Mapping[Union[str, int], ArrayLike]],
        from_spec: str,
        to_spec: str,
        *,
        on_error: str = "raise",
    ) -> np.ndarray:
        """Converts samples from one spec to another.

        ``values`` is array-like of shape (N, k), k the input spec's value count in its order
        (4 for ``quat``, 3 for ``ypr``, 9 for ``matrix``, …, a record's items after its
        orientation: docs/conventions.md §8), or a single sample of shape (k,). A record may
        also come as a dict of its items keyed by label or index (see
        :meth:`convert_records`). Returns a float64 array of shape (N, m) (or (m,) for a
        single sample) in the output spec's value order. Inputs larger than ``batch_size`` go
        as several calls.

        Rejected samples (NaN, a zero quaternion, a matrix that is not a rotation, a
        covariance that is not symmetric or not positive semi-definite, …): with
        ``on_error="raise"`` (the default) a :class:`BadSamplesError` lists them all, with
        their row indices, and carries the result; with ``on_error="nan"`` their rows are NaN.

        Raises :class:`InvalidArgumentError` for a bad spec (the server's message names the
        word), specs whose items differ, or values whose shape does not fit the spec,
        :class:`UnavailableError` when no server answers, :class:`DeadlineExceededError` when
        ``timeout`` passes.
        """
        result = self._convert_rows(values, from_spec, to_spec, on_error)
        if result.errors and on_error == "raise":
            raise BadSamplesError(result.errors, result.values)
        return result.values

    def convert_records(
        self,
        values: Union[ArrayLike, Mapping[Union[str, int], ArrayLike]],
        from_spec: str,
        to_spec: str,
        *,
        on_error: str = "raise",
    ) -> RecordResult:
        """Converts records (docs/conventions.md §8) and returns them with their items.

        As :meth:`convert`, but returns a :class:`RecordResult`: ``values`` (N, m) as
        :meth:`convert` returns them, ``items`` the output items by label or index
        (``result.items["gyro"]`` (N, 3), ``result.items["cov1"]`` (N, 3, 3),
        ``result.items[0]`` the orientation (N, width)), ``errors`` and ``conversion``.

        ``values`` is the (N, k) rows, or a dict of the ``from`` spec's items keyed by label
        or index, each (N, *shape) or (N, width) — e.g. ``{"orientation": q, "gyro": w,
        "accel": a}`` — assembled in the spec's order (one sample: each item without N). A
        sequence of items is not accepted: a list of lists already means rows. Every item must
        be given once; a dict costs one extra call, the first time a pair of specs is seen, to
        learn the layout (:meth:`conversion`).

        With ``on_error="raise"`` a :class:`BadSamplesError` carries this result as
        ``result``; with ``"nan"`` the rejected rows are NaN and listed in ``errors``.
        """
        result = self._convert_rows(values, from_spec, to_spec, on_error)
        if result.errors and on_error == "raise":
            raise BadSamplesError(result.errors, result.values, result)
        return result

    def conversion(self, from_spec: str, to_spec: str) -> ConversionInfo:
        """Returns how the server reads a pair of specs — canonical texts, widths, value names,
        each item's offset and width — by converting no samples. Cached per pair. Raises
        :class:`InvalidArgumentError` for a bad spec or specs whose items differ."""
        key = (from_spec, to_spec)
        info = self._layouts.get(key)
        if info is None:
            request = convert_pb2.ConvertRequest(
                **{"from": _wire.spec(from_spec), "to": _wire.spec(to_spec)}
            )
            response, _ = self._unary(self._convert, request)
            info = _wire.conversion_info(response.conversion)
            if len(self._layouts) >= 256:  # a bound for callers that make up specs
                self._layouts.clear()
            self._layouts[key] = info
        return info

    def _rows(
        self, values: Any, from_spec: str, to_spec: str, what: str = "values"
    ) -> Tuple[np.ndarray, bool]:
        """The (N, k) input rows of ``values``, assembled from a dict of items if need be,
        and whether they were a single sample."""
        if isinstance(values, Mapping):
            info = self.conversion(from_spec, to_spec)
            return assemble(values, info.input_items, info.input_width, what)
        return _wire.as_samples(values, what)

    def _convert_rows(
        self, values: Any, from_spec: str, to_spec: str, on_error: str
    ) -> RecordResult:
        """Converts every row, batch_size at a time; NaN rows for the rejected samples."""
        if on_error not in ("raise", "nan"):
            raise invalid_argument(f"on_error={on_error!r} is not one of 'raise', 'nan'")
        samples, single = self._rows(values, from_spec, to_spec)
        n, k = samples.shape
        request_from, request_to = _wire.spec(from_spec), _wire.spec(to_spec)
        out: Optional[np.ndarray] = None
        info: Any = None
        errors: List[SampleError] = []
        start = 0
        while True:
            chunk = samples[start : start + self._batch_size]
            request = convert_pb2.ConvertRequest(**{"from": request_from, "to": request_to})
            _wire.fill_batch(request.batch, chunk, None)
            response, packed = self._unary(self._convert, request)
            if out is None:
                info = response.conversion
                if k != info.input_width and (n > 0 or k != 0):
                    raise invalid_argument(
                        f"values have {k} columns, but spec '{getattr(info, 'from')}' takes "
                        f"{info.input_width} ({' '.join(info.input_value_names)})"
                    )
                out = np.empty((n, info.output_width))
            if response.result.sample_count != chunk.shape[0]:
                raise DataLossError(
                    grpc.StatusCode.DATA_LOSS,
                    f"Convert answered {response.result.sample_count} samples for "
                    f"{chunk.shape[0]} sent (rows {start} to {start + chunk.shape[0] - 1})",
                )
            out[start : start + chunk.shape[0]] = _wire.result_arrays(
                response.result, info.output_width, packed
            )[0]
            errors.extend(_wire.sample_errors(response.result, offset=start))
            start += chunk.shape[0]
            if start >= n:
                break
        assert out is not None
        return RecordResult(
            values=out[0] if single else out,
            conversion=_wire.conversion_info(info),
            errors=errors,
        )

    def describe(self) -> describe_pb2.DescribeResponse:
        """Returns what the server supports: every representation with its value names,
        the Euler sequences, options, units, frame letters and presets (with their triads),
        the server's limits and tolerances, and its version (an orient.v1 DescribeResponse)."""
        return self._unary(self._stub.Describe, describe_pb2.DescribeRequest())

    def detect(
        self,
        orientation: ArrayLike,
        orientation_times_ns: ArrayLike,
        accel: ArrayLike,
        imu_times_ns: ArrayLike,
        gyro: Optional[ArrayLike] = None,
        *,
        representation: str = "auto",
        accel_unit: str = "m_s2",
        accel_sign: int = 1,
        gyro_unit: str = "rad",
        pair_tolerance_ns: Optional[int] = None,
        batch_size: int = 8192,
    ) -> DetectResult:
        """Asks the server which convention a log's orientations are in, from the log itself
        (docs/conventions.md §10), and returns its :class:`DetectResult`: a verdict
        (``"confident"``, ``"ambiguous"``, ``"insufficient"``, ``"no_fit"``), the ranked
        candidates (``result.best.spec`` is the ``from`` spec to use, without a frame) and what
        the data cannot tell.

        ``orientation``: (N, k) samples; ``orientation_times_ns``: N integer nanoseconds.
        ``accel``: (M, 3) specific force, +g up at rest, in the IMU's axes; ``gyro``: (M, 3)
        or None; ``imu_times_ns``: M integer nanoseconds on the orientation's clock. The two
        streams need not share timestamps: the server pairs each IMU sample with the nearest
        orientation within ``pair_tolerance_ns`` (None: the server's default, 10 ms).
        ``representation``: what the orientation is as far as you know it — ``"quat"``,
        ``"euler"``, ``"ypr"``, ``"rpy"``, ``"matrix"``, ``"axisangle"``, ``"rotvec"``,
        ``"mrp"`` — or ``"auto"`` (every one with k values); the order, sequence, unit and
        ``passive`` are what is detected. ``accel_unit``: ``"m_s2"`` or ``"g"``;
        ``accel_sign``: -1 for an API that reports +g down at rest (the data cannot reveal
        that sign: it reads as the opposite up axis); ``gyro_unit``: ``"rad"`` or ``"deg"``
        (per second).

        The log goes as one client-streaming call, ``batch_size`` samples a request,
        orientation and IMU samples interleaved by time, so that a log of any length fits the
        message limit (the server's own limit is Describe's ``max_detect_samples``). The
        client's ``timeout`` is the whole call's deadline.

        Raises :class:`InvalidArgumentError` (a ValueError) naming the argument for a bad
        shape, dtype or option before anything is sent, and for what the server refuses (a
        value count the representation does not have, timestamps that decrease); the other
        errors of the client as for every call.
        """
        self._check_open()
        if isinstance(batch_size, bool) or not isinstance(batch_size, (int, np.integer)) or (
            batch_size < 1
        ):
            raise invalid_argument(f"batch_size={batch_size!r} must be an integer of at least 1")
        log = _detect.check_log(
            orientation, orientation_times_ns, accel, imu_times_ns, gyro, representation,
            accel_unit, accel_sign, gyro_unit, pair_tolerance_ns,
        )
        try:
            response = self._stub.Detect(
                _detect.requests(log, int(batch_size)),
                timeout=self._timeout,
                metadata=self._metadata,
            )
        except grpc.RpcError as e:
            raise from_rpc_error(e) from None
        return _detect.result(response)

    def health(self, service: str = "") -> str:
        """Returns the server's serving status from grpc.health.v1, e.g. ``"SERVING"`` or
        ``"NOT_SERVING"``; ``service`` is "" for the whole server or
        ``"orient.v1.OrientService"``. Raises :class:`NotFoundError` for an unknown service,
        :class:`UnavailableError` when no server answers."""
        request_type, response_type = _health_messages()
        check = self._channel.unary_unary(
            _HEALTH_CHECK,
            request_serializer=request_type.SerializeToString,
            response_deserializer=response_type.FromString,
        )
        response = self._unary(check, request_type(service=service))
        status = response_type.DESCRIPTOR.enum_types_by_name["ServingStatus"]
        value = status.values_by_number.get(response.status)
        return value.name if value is not None else str(response.status)

    # The stream ----------------------------------------------------------------------------

    def stream(
        self,
        batches: Iterable[Union[ArrayLike, Batch]],
        from_spec: str,
        to_spec: str,
        *,
        source_id: str = "",
        timeout: Optional[float] = None,
        continuous: bool = False,
        resample_hz: Optional[float] = None,
        max_gap_s: Optional[float] = None,
        max_gap_ns: Optional[int] = None,
        resample_method: str = "slerp",
    ) -> Iterator[StreamResult]:
        """Converts a stream of batches over one bidirectional ConvertStream call.

        ``batches`` is any iterable (a list, or a generator following a live source) of
        arrays of shape (n, k), or of :class:`Batch` objects to add timestamps or to change
        the specs from that batch on. Yields one :class:`StreamResult` per batch, in order,
        as the answers arrive: the values (n, m), the gimbal-lock flags, the per-sample
        errors (a bad sample never ends the stream), the timestamps, and the conversion on
        the first result and after a spec change. A record's items (docs/conventions.md §8)
        are in ``result.items`` by label or index; a batch may also be a dict of the ``from``
        spec's items, as :meth:`convert_records` takes (the layout costs one unary call per
        pair of specs, the first time).

        Options: ``source_id`` (an id of the data's source, echoed back); ``timeout``, the
        deadline in seconds of the whole stream (None: no deadline).

        Per-stream state (orient.v1 StreamOptions, fixed for the whole stream):

        - ``continuous``: quaternion outputs keep the hemisphere of the previous output (no
          sign flips); Euler angles are unwrapped against the previous output (no 2π jumps at
          ±180°, they may leave their canonical ranges) and held steady through gimbal lock
          (the third angle keeps its value, the first takes the rest).
        - ``resample_hz``: output at exactly this rate on the grid t_k = round(k·1e9/F) ns of
          the timestamps' own clock, by slerp between the two input samples around each grid
          point. Needs ``timestamps_ns`` on every batch. Each result then holds the grid
          outputs its batch completed (``values``/``timestamps_ns``, any number of rows), while
          ``errors`` index the batch's input samples.
        - ``resample_method`` (docs/conventions.md §9): ``"slerp"`` (the default, as above)
          or ``"mean"``: each grid point t_k is the chordal L2 mean of the samples in
          [t_k − P/2, t_k + P/2), P = 1/resample_hz (decimation without aliasing; a record's
          items averaged entry-wise). A window is answered once a later sample arrives, the
          last one in the end-of-stream result. Any other value raises
          :class:`InvalidArgumentError` here; ``"mean"`` without ``resample_hz`` is the
          server's INVALID_ARGUMENT.
        - ``max_gap_s`` (seconds) or ``max_gap_ns`` (integer nanoseconds), not both: a step
          between good samples longer than this is reported in ``StreamResult.gaps`` and never
          resampled across.

        Derived items (docs/conventions.md §9): ``to_spec`` may end with
        ``angvel:body:derived`` or ``angvel:world:derived`` (``:deg`` for deg/s), e.g.
        ``"quat+angvel:body:derived"``: the angular velocity computed from the stream's own
        orientations and ``timestamps_ns`` (needed on every batch), which the ``from`` spec
        does not list. Each sample is answered when the next one arrives, so a result holds the
        outputs of the samples before (``values``, ``timestamps_ns`` and
        ``derived_status``, any number of rows); the last sample comes in one more result after
        the last batch, ``end_of_stream`` True. Bad samples are answered too, as NaN rows in
        order. :meth:`convert` refuses a derived spec (a batch alone has no neighbours).

        Resampling interpolates a record's items linearly between the same two input samples
        and converts them with the slerped orientation; ``continuous`` applies to the
        orientation alone.

        Timestamps must increase strictly over the stream: a sample whose timestamp is not after
        the previous good one gets a ``SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER`` error and the
        stream goes on. Every result carries ``summary``, the stream's running totals (samples
        in and out, errors by code, gimbal-locked outputs, gaps, covariances "not provided",
        derived outputs one-sided or unavailable); the last one's is the stream's.

        Nothing is lost silently: every result is checked to answer its batch, by sequence
        number, in order, with one row per sample (a derived stream: one per sample over the
        stream, the end-of-stream result included); a stream that ends early or answers out of
        order raises :class:`DataLossError`. A bad spec raises :class:`InvalidArgumentError`
        (the stream ends there); leaving the loop early cancels the stream.
        """
        self._check_open()
        options = _wire.stream_options(
            continuous, resample_hz, max_gap_s, max_gap_ns, resample_method
        )
        resampling = bool(resample_hz)
        mean = resample_method == "mean"
        pending: Deque[Tuple[int, int, int, bool]] = collections.deque()
        failure: List[BaseException] = []

        def requests() -> Iterator[convert_pb2.ConvertStreamRequest]:
            sequence = 0
            specs = [from_spec, to_spec]  # in force, for the layout of a dict of items
            try:
                for item in batches:
                    if isinstance(item, Batch):
                        values, times = item.values, item.timestamps_ns
                        new_from, new_to = item.from_spec, item.to_spec
                    else:  # a plain array, the common case
                        values, times, new_from, new_to = item, None, None, None
                    specs = [new_from or specs[0], new_to or specs[1]]
                    samples, _ = self._rows(values, specs[0], specs[1], f"batch {sequence + 1}")
                    timestamps = _wire.as_timestamps(times, samples.shape[0])
                    sequence += 1
                    request = convert_pb2.ConvertStreamRequest(sequence=sequence)
                    # The first request sets the specs; a later one only changes them.
                    if sequence == 1:
                        new_from, new_to = new_from or from_spec, new_to or to_spec
                        if source_id:
                            request.source_id = source_id
                        if options is not None:
                            request.options.CopyFrom(options)
                    if new_from:
                        getattr(request, "from").CopyFrom(_wire.spec(new_from))
                    if new_to:
                        request.to.CopyFrom(_wire.spec(new_to))
                    _wire.fill_batch(request.batch, samples, timestamps)
                    # One thread appends, one pops: deque's append and popleft are atomic.
                    pending.append(
                        (sequence, samples.shape[0], samples.shape[1], bool(new_from or new_to))
                    )
                    yield request
            except Exception as e:  # reported to the caller once the answers so far are in
                failure.append(e)

        call = self._convert_stream(requests(), timeout=timeout, metadata=self._metadata)
        finished = False
        track = _OutputTracker(resampling, mean)
        try:
            info = None
            items: List[RecordItem] = []
            for response, packed in _rpc_errors_raised(call):
                if response.end_of_stream:
                    sequence, n = track.end(response, pending), 0
                    conversion = None
                else:
                    sequence, n, k, sets_spec = track.next(response, pending)
                    conversion = None
                    if response.HasField("conversion"):
                        info = response.conversion
                        conversion = _wire.conversion_info(info)
                        items = conversion.output_items
                        track.derives = _wire.derives_items(info.to)
                    elif sets_spec or info is None:
                        raise InternalError(
                            grpc.StatusCode.INTERNAL,
                            f"ConvertStream: the answer to batch {sequence} has no "
                            "ConversionInfo although the batch set the specs",
                        )
                    if n and k != info.input_width:
                        raise invalid_argument(
                            f"batch {sequence} has {k} columns, but spec "
                            f"'{getattr(info, 'from')}' takes {info.input_width} "
                            f"({' '.join(info.input_value_names)})"
                        )
                assert info is not None  # the end-of-stream answer comes after the first
                result = response.result
                outputs = track.outputs(sequence, n, result, info.output_width)
                values, gimbal_lock = _wire.result_arrays(
                    result, info.output_width, packed, outputs
                )
                yield StreamResult(
                    sequence=sequence,
                    values=values,
                    gimbal_lock=gimbal_lock,
                    errors=_wire.sample_errors(result),
                    timestamps_ns=_wire.result_timestamps(result),
                    conversion=conversion,
                    source_id=response.source_id,
                    input_count=n,
                    gaps=_wire.gaps(response),
                    summary=_wire.summary(response),
                    output_items=items,
                    derived_status=_wire.derived_status(result) if track.derives else None,
                    end_of_stream=response.end_of_stream,
                )
            finished = True
        finally:
            if not finished:
                call.cancel()
        if failure:
            raise failure[0]
        unanswered = list(pending)  # a snapshot: the sending thread may still be appending
        if unanswered:
            raise DataLossError(
                grpc.StatusCode.DATA_LOSS,
                f"ConvertStream: the stream ended with batches {unanswered[0][0]} to "
                f"{unanswered[-1][0]} ({sum(p[1] for p in unanswered)} samples) unanswered",
            )
        if track.owed:
            raise DataLossError(
                grpc.StatusCode.DATA_LOSS,
                f"ConvertStream: the stream ended owing the outputs of its last {track.owed} "
                "samples (a derived item answers each sample one behind, the last at the end)",
            )

    # Helpers -------------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._closed:
            raise error_for(grpc.StatusCode.FAILED_PRECONDITION, "the client is closed")

    def _unary(self, method: Any, request: Any) -> Any:
        self._check_open()
        try:
            return method(request, timeout=self._timeout, metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from None


class _OutputTracker:
    """Matches a stream's answers to its batches and checks their output counts: one per
    sample (plain), any number (resampling), or one per sample over the stream, one sample
    behind (a derived item: ``owed`` counts the samples still to be answered). The stream
    ends with one more answer, end_of_stream, when it holds outputs back (derived or mean)."""

    def __init__(self, resampling: bool, mean: bool) -> None:
        self.resampling = resampling
        self.mean = mean
        self.derives = False  # the conversion in force has a derived item
        self.owed = 0
        self.last_sequence = 0
        self.ended = False

    def next(self, response: Any, pending: Deque[Tuple[int, int, int, bool]]) -> Any:
        """Returns the batch (sequence, n, k, sets_spec) that ``response`` answers."""
        self._check_not_ended(response)
        expected = pending.popleft() if pending else None
        if expected is None or response.sequence != expected[0]:
            raise DataLossError(
                grpc.StatusCode.DATA_LOSS,
                f"ConvertStream: got the answer to batch {response.sequence}, "
                + (
                    f"but batch {expected[0]} is next and got none"
                    if expected
                    else "but every batch sent was already answered"
                ),
            )
        self.last_sequence = expected[0]
        return expected

    def end(self, response: Any, pending: Deque[Tuple[int, int, int, bool]]) -> int:
        """Checks the end-of-stream answer; returns its sequence, the last batch's."""
        self._check_not_ended(response)
        if pending:
            raise DataLossError(
                grpc.StatusCode.DATA_LOSS,
                f"ConvertStream: the end-of-stream answer came before batch {pending[0][0]}'s",
            )
        if not (self.derives or self.mean) or response.sequence != self.last_sequence:
            raise InternalError(
                grpc.StatusCode.INTERNAL,
                f"ConvertStream: an end-of-stream answer (sequence {response.sequence}) in a "
                f"stream that holds nothing back, or not after its last batch "
                f"({self.last_sequence})",
            )
        self.ended = True
        return response.sequence

    def outputs(self, sequence: int, n: int, result: Any, width: int) -> int:
        """Returns the number of outputs ``result`` holds, checked."""
        if result.sample_count != n:
            self._lost(
                sequence,
                f"{result.sample_count} samples ({len(result.values)} values) for {n} sent",
            )
        if self.resampling:
            outputs = result.output_count
        elif self.derives:
            self.owed += n
            outputs = result.output_count
            if outputs > self.owed:
                self._lost(sequence, f"{outputs} outputs where {self.owed} samples were due")
            self.owed -= outputs
        else:
            outputs = _wire.output_count(result)
            if outputs != n:
                self._lost(sequence, f"{outputs} outputs for {n} samples")
        if len(result.values) != outputs * width:
            self._lost(sequence, f"{len(result.values)} values for {outputs} outputs of {width}")
        if self.derives and len(result.derived_status) != outputs:
            self._lost(sequence, f"{len(result.derived_status)} derived statuses, {outputs} due")
        return outputs

    def _check_not_ended(self, response: Any) -> None:
        if self.ended:
            raise DataLossError(
                grpc.StatusCode.DATA_LOSS,
                f"ConvertStream: an answer (sequence {response.sequence}) after the "
                "end-of-stream one",
            )

    @staticmethod
    def _lost(sequence: int, what: str) -> None:
        raise DataLossError(
            grpc.StatusCode.DATA_LOSS, f"ConvertStream: the answer to batch {sequence} holds {what}"
        )


def _pem(source: Optional[PemSource], name: str) -> Optional[bytes]:
    """The PEM bytes of ``source`` (bytes as given, else read from the path), or None."""
    if source is None or isinstance(source, bytes):
        return source
    try:
        data = pathlib.Path(source).read_bytes()
    except OSError as e:
        raise invalid_argument(f"{name}={os.fspath(source)!r}: cannot read: {e.strerror}") from None
    if not data:
        raise invalid_argument(f"{name}={os.fspath(source)!r}: the file is empty")
    return data


def _service_config(lb: str) -> str:
    """The channel's service config: the policy, and for round_robin health checks, so that a
    server shutting down (NOT_SERVING first) stops being picked before it refuses calls."""
    config: dict = {"loadBalancingConfig": [{lb: {}}]}
    if lb == "round_robin":
        config["healthCheckConfig"] = {"serviceName": "orient.v1.OrientService"}
    return json.dumps(config)


def _rpc_errors_raised(call: Any) -> Iterator[Any]:
    """Iterates a response stream, turning a failed call into its OrientError."""
    try:
        yield from call
    except grpc.RpcError as e:
        raise from_rpc_error(e) from None


@functools.lru_cache(maxsize=None)
def _health_messages() -> Tuple[Type[Any], Type[Any]]:
    """The grpc.health.v1 request and response classes, built from the descriptor set that the
    build puts beside the stubs, in a private pool (so that they never clash with
    grpcio-health-checking's copy in the default pool)."""
    data = (pathlib.Path(__file__).parent / "_proto" / "health.desc").read_bytes()
    pool = descriptor_pool.DescriptorPool()
    for file_proto in descriptor_pb2.FileDescriptorSet.FromString(data).file:
        pool.Add(file_proto)
    factory = message_factory.MessageFactory(pool)
    return (
        factory.GetPrototype(pool.FindMessageTypeByName("grpc.health.v1.HealthCheckRequest")),
        factory.GetPrototype(pool.FindMessageTypeByName("grpc.health.v1.HealthCheckResponse")),
    )
