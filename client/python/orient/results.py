"""The results the orient client returns: plain dataclasses around numpy arrays.

A record's items (docs/conventions.md §8) are offered by name or index through ``.items``
(:class:`orient.Items`), views of ``values`` shaped per item (orient/records.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Union

import numpy as np

from orient.records import Items, RecordItem, assemble

__all__ = [
    "SampleError",
    "ConversionInfo",
    "Batch",
    "Gap",
    "StreamSummary",
    "StreamResult",
    "RecordResult",
]


@dataclass(frozen=True)
class SampleError:
    """One sample the server rejected (docs/conventions.md §4).

    ``index`` is the sample's row in its batch (for :meth:`orient.Client.convert`, in the whole
    input); ``code`` the wire name, e.g. ``"SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL"``;
    ``message`` names the spec, its value order and the bad value.
    """

    index: int
    code: str
    message: str


@dataclass(frozen=True)
class ConversionInfo:
    """A conversion as the server understood it: canonical specs, widths, value names, and
    where each item of a record lies (``input_items`` / ``output_items``: the orientation
    first if any, then the items; one ``"orientation"`` item from a server that predates
    records)."""

    from_spec: str
    to_spec: str
    input_width: int
    output_width: int
    input_names: List[str]
    output_names: List[str]
    input_items: List[RecordItem] = field(default_factory=list)
    output_items: List[RecordItem] = field(default_factory=list)

    def assemble(self, parts: Mapping[Union[str, int], object]) -> np.ndarray:
        """Returns the (N, input_width) input rows made of per-item arrays, keyed by the
        ``from`` spec's labels or indices (see :func:`orient.records.assemble`); one sample's
        parts give shape (input_width,). Raises InvalidArgumentError for parts that do not
        fit."""
        rows, single = assemble(parts, self.input_items, self.input_width)
        return rows[0] if single else rows

    def split_input(self, values: np.ndarray) -> Items:
        """Returns the items of input ``values`` of this conversion, by label or index."""
        return Items(values, self.input_items)

    def split_output(self, values: np.ndarray) -> Items:
        """Returns the items of output ``values`` of this conversion, by label or index."""
        return Items(values, self.output_items)


@dataclass
class Batch:
    """One batch for :meth:`orient.Client.stream`, when a plain array is not enough.

    ``values`` has shape (n, k) in the spec's value order, or is a dict of a record's items
    keyed by label or index (:meth:`ConversionInfo.assemble`); ``timestamps_ns`` is empty or n
    integers (any epoch), returned untouched; ``from_spec`` / ``to_spec`` change the
    conversion from this batch on.
    """

    values: object
    timestamps_ns: Optional[object] = None
    from_spec: Optional[str] = None
    to_spec: Optional[str] = None


@dataclass(frozen=True)
class Gap:
    """A step between two consecutive good samples of a stream longer than its ``max_gap``.

    ``from_ns`` / ``to_ns`` are the timestamps (ns) of the good samples before and after it;
    ``skipped_grid_points`` is, when resampling, how many grid points in between were not
    output (never invented), else 0.
    """

    from_ns: int
    to_ns: int
    skipped_grid_points: int = 0


@dataclass(frozen=True)
class StreamSummary:
    """A stream's running totals up to and including one result (the last result's summary is
    the whole stream's).

    ``samples_in``: input samples (good and bad); ``samples_out``: outputs (grid points when
    resampling); ``errors``: rejected input samples, and ``errors_by_code`` the same by wire
    code name (e.g. ``{"SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER": 2}``); ``gimbal_locked``:
    outputs flagged locked; ``gaps``: gaps reported; ``skipped_grid_points``: grid points not
    output; ``covariances_not_provided``: good outputs of a record holding a covariance "not
    provided" (first element −1, passed through unchanged: docs/conventions.md §8);
    ``derived_one_sided`` / ``derived_unavailable``: good outputs whose derived items
    (docs/conventions.md §9) are one-sided (the stream's last sample) or NaN (not computable).
    """

    samples_in: int = 0
    samples_out: int = 0
    errors: int = 0
    errors_by_code: Dict[str, int] = field(default_factory=dict)
    gimbal_locked: int = 0
    gaps: int = 0
    skipped_grid_points: int = 0
    covariances_not_provided: int = 0
    derived_one_sided: int = 0
    derived_unavailable: int = 0


@dataclass
class StreamResult:
    """The answer to one batch of a stream, in input order.

    ``values`` has shape (n, m) in the output spec's value order, with NaN rows for the rejected
    samples listed in ``errors``; ``gimbal_lock`` is a bool array of n flags (all False unless
    the output is Euler angles: see docs/conventions.md §3); ``timestamps_ns`` is the batch's
    timestamps, or None; ``conversion`` is set on the first result and whenever a batch changed
    the specs.

    When the stream resamples (``resample_hz``), ``values``, ``gimbal_lock`` and
    ``timestamps_ns`` are the M grid outputs this batch completed (M may be more or fewer than
    the batch's n samples, or 0), while ``errors`` (and :attr:`good`) still index the batch's
    ``input_count`` input samples. ``gaps`` lists the gaps that ended in this batch;
    ``summary`` the stream's running totals.

    ``items`` gives a record's output items by label or index (``result.items["gyro"]``:
    (n, 3)), laid out by ``output_items``, the items of the conversion in force (set on every
    result, unlike ``conversion``).

    Streams that hold outputs back (docs/conventions.md §9): with a derived item in the ``to``
    spec (``"quat+angvel:body:derived"``) ``values``, ``gimbal_lock`` and ``timestamps_ns``
    are the outputs of the samples before — each sample is answered when its successor
    arrives, so the outputs lag the input by one and may straddle batches — and
    ``derived_status`` names how each output's derived values were made: ``"centred"`` (from
    both neighbours), ``"one_sided"`` (the stream's last sample, from its predecessors) or
    ``"unavailable"`` (NaN: the first sample, either side of a gap or of a bad sample); it
    is None for a conversion without a derived item. The stream's last outputs (the last
    sample, or with ``resample_method="mean"`` the last window) come in one more result
    after the last batch, with ``end_of_stream`` True, the last batch's ``sequence`` and
    ``input_count`` 0.
    """

    sequence: int
    values: np.ndarray
    gimbal_lock: np.ndarray
    errors: List[SampleError] = field(default_factory=list)
    timestamps_ns: Optional[np.ndarray] = None
    conversion: Optional[ConversionInfo] = None
    source_id: str = ""
    input_count: Optional[int] = None
    gaps: List[Gap] = field(default_factory=list)
    summary: Optional[StreamSummary] = None
    output_items: List[RecordItem] = field(default_factory=list)
    derived_status: Optional[np.ndarray] = None
    end_of_stream: bool = False

    @property
    def items(self) -> Items:
        """The output items, by label or index: views of ``values``, (n, 3) for vec/angvel,
        (n, 3, 3) for cov, (n, 6, 6) for cov6, (n, width) for the orientation."""
        return Items(self.values, self.output_items)

    @property
    def ok(self) -> bool:
        """True if every sample of the batch converted."""
        return not self.errors

    @property
    def good(self) -> np.ndarray:
        """A bool mask of the batch's input samples that converted."""
        n = self.values.shape[0] if self.input_count is None else self.input_count
        mask = np.ones(n, dtype=bool)
        for e in self.errors:
            mask[e.index] = False
        return mask


@dataclass
class RecordResult:
    """The answer of :meth:`orient.Client.convert_records`: N converted records.

    ``values`` has shape (N, m) in the ``to`` spec's value order (or (m,) for a single
    sample), NaN rows for the samples in ``errors`` (with ``on_error="nan"``);
    ``conversion`` says how the server read both specs. ``items`` gives the record's items by
    label or index: ``result.items["gyro"]`` (N, 3), ``result.items["cov1"]`` (N, 3, 3),
    ``result.items[0]`` the orientation (N, width).
    """

    values: np.ndarray
    conversion: ConversionInfo
    errors: List[SampleError] = field(default_factory=list)

    @property
    def items(self) -> Items:
        """The output items, by label or index (views of ``values``)."""
        return Items(self.values, self.conversion.output_items)

    @property
    def ok(self) -> bool:
        """True if every sample converted."""
        return not self.errors

    @property
    def good(self) -> np.ndarray:
        """A bool mask of the samples that converted."""
        mask = np.ones(self.values.shape[0] if self.values.ndim == 2 else 1, dtype=bool)
        for e in self.errors:
            mask[e.index] = False
        return mask
