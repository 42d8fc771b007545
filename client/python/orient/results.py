"""The results the orient client returns: plain dataclasses around numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

__all__ = ["SampleError", "ConversionInfo", "Batch", "StreamResult"]


@dataclass(frozen=True)
class SampleError:
    """One sample the server rejected (CONVENTIONS.md §4).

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


@dataclass
class StreamResult:
    """The answer to one batch of a stream, in input order.

    ``values`` has shape (n, m) in the output spec's value order, with NaN rows for the rejected
    samples listed in ``errors``; ``gimbal_lock`` is a bool array of n flags (all False unless
    the output is Euler angles: see docs/conventions.md §3); ``timestamps_ns`` is the batch's
    timestamps, or None; ``conversion`` is set on the first result and whenever a batch changed
    the specs.
    """

    sequence: int
    values: np.ndarray
    gimbal_lock: np.ndarray
    errors: List[SampleError] = field(default_factory=list)
    timestamps_ns: Optional[np.ndarray] = None
    conversion: Optional[ConversionInfo] = None
    source_id: str = ""

    @property
    def ok(self) -> bool:
        """True if every sample of the batch converted."""
        return not self.errors

    @property
    def good(self) -> np.ndarray:
        """A bool mask of the samples that converted."""
        mask = np.ones(self.values.shape[0], dtype=bool)
        for e in self.errors:
            mask[e.index] = False
        return mask
