"""A record's items, by name or by index: views of the one (N, width) array a conversion uses.

A spec is a record (docs/conventions.md §8): an optional orientation, then items such as
``gyro=angvel:body`` or ``cov:world``, each labelled by its name, or by its kind and count
among its kind (``vec1``, ``cov6_1``); an unnamed orientation is ``orientation``. The wire
keeps a sample as one row of values; :class:`Items` cuts the rows into the items, shaped as
numpy users expect:

============================  ================  ==============================
item                          shape per sample  layout
============================  ================  ==============================
orientation (any repr)        (width,)          the representation's own order
``vec``, ``angvel``           (3,)              x y z
``cov``                       (3, 3)            Σ[i, j], row-major on the wire
``cov6``                      (6, 6)            ROS order x y z rx ry rz
============================  ================  ==============================

>>> r = client.convert_records(values, "quat+gyro=angvel:body@ned", "quat+gyro=angvel:body@ros")
>>> r.items["gyro"].shape, r.items[0].shape   # by label, or by position in the record
((N, 3), (N, 4))

:func:`assemble` does the reverse: per-item arrays, keyed by label or index, into the rows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterator, List, Mapping, Sequence, Tuple, Union

import numpy as np

from orient.errors import invalid_argument

__all__ = ["RecordItem", "Items", "assemble", "item_shape"]

@dataclass(frozen=True)
class RecordItem:
    """Where one item lies in a sample (orient.v1 RecordItemInfo).

    ``label``: its name, or kind and count (``"vec1"``), or ``"orientation"``; ``kind``: one
    of ``"orientation"``, ``"vec"``, ``"angvel"``, ``"cov"``, ``"cov6"``; ``offset`` and
    ``width``: its first value's column and its number of values.
    """

    label: str
    kind: str
    offset: int
    width: int


def item_shape(item: RecordItem) -> Tuple[int, ...]:
    """Returns one sample's shape of the item: (3, 3) for cov, (6, 6) for cov6, else
    (width,)."""
    if item.kind == "cov" and item.width == 9:
        return (3, 3)
    if item.kind == "cov6" and item.width == 36:
        return (6, 6)
    return (item.width,)


Key = Union[str, int]


def _index(layout: Sequence[RecordItem], key: Key) -> int:
    """The position of the item ``key`` names (a label, or an index, negative from the end);
    KeyError naming the record's labels if none."""
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
        i = int(key)
        if -len(layout) <= i < len(layout):
            return i % len(layout)
    else:
        for i, item in enumerate(layout):
            if item.label == key:
                return i
    labels = ", ".join(item.label for item in layout)
    raise KeyError(f"no item {key!r} in this record (items: {labels}; or 0 to {len(layout) - 1})")


class Items(Mapping[str, np.ndarray]):
    """The items of a record array, by label (``items["gyro"]``) or position (``items[1]``).

    ``values`` has shape (N, width) (or (width,) for a single sample); each item comes out as
    a view of it of shape (N, *item_shape): (N, 3) for vec/angvel, (N, 3, 3) for cov,
    (N, 6, 6) for cov6, (N, width) for the orientation. Views: writing to one writes to
    ``values``. Iterating gives the labels in record order; :attr:`layout` the items.
    """

    def __init__(self, values: np.ndarray, layout: Sequence[RecordItem]) -> None:
        self._values = values
        self._layout = list(layout)

    @property
    def layout(self) -> List[RecordItem]:
        """The record's items, in order."""
        return list(self._layout)

    def __getitem__(self, key: Key) -> np.ndarray:  # type: ignore[override]
        item = self._layout[_index(self._layout, key)]
        block = self._values[..., item.offset : item.offset + item.width]
        return block.reshape(self._values.shape[:-1] + item_shape(item))

    def __iter__(self) -> Iterator[str]:
        return (item.label for item in self._layout)

    def __len__(self) -> int:
        return len(self._layout)

    def __repr__(self) -> str:
        parts = ", ".join(f"{i.label}: {i.kind} {item_shape(i)}" for i in self._layout)
        return f"Items({parts})"


def assemble(
    parts: Mapping[Key, object], layout: Sequence[RecordItem], width: int, what: str = "values"
) -> Tuple[np.ndarray, bool]:
    """Returns the (N, width) float64 rows holding ``parts``, and whether they were a single
    sample.

    ``parts`` maps every item of ``layout`` — by label or by index, once each — to its array:
    (N, *item_shape) or (N, item width) for N samples, or item_shape / (item width,) for one
    sample (then every part must be one sample). Raises InvalidArgumentError for an unknown,
    repeated or missing item, a shape that is not the item's, or row counts that differ.
    """
    labels = ", ".join(item.label for item in layout)
    given: Dict[int, np.ndarray] = {}
    for key, part in parts.items():
        try:
            i = _index(layout, key)
        except KeyError:
            raise invalid_argument(
                f"{what}: no item {key!r} in the spec (its items: {labels})"
            ) from None
        if i in given:
            raise invalid_argument(f"{what}: item '{layout[i].label}' is given twice")
        try:
            given[i] = np.asarray(part, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise invalid_argument(
                f"{what}: item '{layout[i].label}': not an array of numbers ({e})"
            ) from None
    missing = [item.label for i, item in enumerate(layout) if i not in given]
    if missing:
        raise invalid_argument(
            f"{what}: missing item(s) {', '.join(missing)} (the spec's items: {labels})"
        )
    rows: Dict[int, int] = {}  # item -> N, or -1 for a single sample
    for i, array in given.items():
        item, shape = layout[i], item_shape(layout[i])
        if array.shape in (shape, (item.width,)):
            rows[i] = -1
        elif array.ndim >= 1 and array.shape[1:] in (shape, (item.width,)):
            rows[i] = array.shape[0]
        else:
            raise invalid_argument(
                f"{what}: item '{item.label}' ({item.kind}) has shape {array.shape}; expected "
                f"(N, {', '.join(map(str, shape))}), (N, {item.width}) or one sample's "
                f"{shape}"
            )
    counts = set(rows.values())
    if len(counts) > 1:
        described = ", ".join(
            f"{layout[i].label}: {'one sample' if n < 0 else n}" for i, n in sorted(rows.items())
        )
        raise invalid_argument(f"{what}: the items have different sample counts ({described})")
    n = counts.pop() if counts else 0
    single = n < 0
    out = np.empty((1 if single else n, width))
    for i, array in given.items():
        item = layout[i]
        out[:, item.offset : item.offset + item.width] = array.reshape(-1, item.width)
    return out, single
