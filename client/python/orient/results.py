"""The results the orient client returns: plain dataclasses around numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

__all__ = ["SampleError", "ConversionInfo", "Batch", "Gap", "StreamSummary", "StreamResult"]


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
    """A conversion as the server understood it: canonical specs, widths and value names."""

    from_spec: str
    to_spec: str
    input_width: int
    output_width: int
    input_names: List[str]
    output_names: List[str]


@dataclass
class Batch:
    """One batch for :meth:`orient.Client.stream`, when a plain array is not enough.

    ``values`` has shape (n, k) in the spec's value order; ``timestamps_ns`` is empty or n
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
    output.
    """

    samples_in: int = 0
    samples_out: int = 0
    errors: int = 0
    errors_by_code: Dict[str, int] = field(default_factory=dict)
    gimbal_locked: int = 0
    gaps: int = 0
    skipped_grid_points: int = 0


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
