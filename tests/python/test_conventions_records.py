"""docs/conventions.md §8 says where each preset pair takes the values (1, 2, 3) of every vector
item. Every row of that table, and its worked PX4 case, are sent through the real orientd:
the contract's examples are what the service does."""

from __future__ import annotations

import pathlib
import re
from typing import List, Tuple

import numpy as np
import pytest

import orient

CONVENTIONS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "conventions.md"
COLUMNS = ("vec:world", "vec:body", "angvel:world", "angvel:body")


def _triple(cell: str) -> List[float]:
    return [float(x) for x in cell.strip(" ()").replace("−", "-").split(",")]


def _table() -> List[Tuple[str, str, List[List[float]]]]:
    section = CONVENTIONS.read_text(encoding="utf-8").split("## 8.", 1)[1]
    rows = []
    for line in section.splitlines():
        m = re.match(r"\| `(\w+)` → `(\w+)` \|(.*)\|$", line)
        if not m:
            continue
        cells = [c.strip() for c in m.group(3).split("|")]
        rows.append((m.group(1), m.group(2), [_triple(c) for c in cells[3:7]]))
    return rows


ROWS = _table()


def test_the_table_covers_every_ordered_preset_pair(client: orient.Client) -> None:
    presets = [p.name for p in client.describe().presets]
    assert {(a, b) for a, b, _ in ROWS} == {(a, b) for a in presets for b in presets if a != b}


@pytest.mark.parametrize("from_preset,to_preset,expected", ROWS,
                         ids=[f"{a}-{b}" for a, b, _ in ROWS])
def test_each_row_is_what_the_server_does(client: orient.Client, from_preset: str,
                                          to_preset: str, expected: List[List[float]]) -> None:
    items = "+".join(COLUMNS)
    # The identity orientation, so that body and world items start from the same axes.
    sample = [1, 0, 0, 0] + [1, 2, 3] * len(COLUMNS)
    out = client.convert(np.array([sample], dtype=float), f"quat+{items}@{from_preset}",
                         f"quat+{items}@{to_preset}")
    np.testing.assert_array_equal(out[0, 4:].reshape(4, 3), np.array(expected))


def test_the_worked_px4_case(client: orient.Client) -> None:
    out = client.convert(np.array([[1, 0, 0, 0, 0, 0, 0.1, 0, 0, -9.81]]),
                         "quat+gyro=angvel:body+accel=vec:body@ned",
                         "quat+gyro=angvel:body+accel=vec:world@ros")
    h = np.sqrt(0.5)
    np.testing.assert_allclose(out[0], [h, 0, 0, h, 0, 0, -0.1, 0, 0, 9.81], atol=1e-15)


def test_the_covariance_example_swaps_north_and_east(client: orient.Client) -> None:
    out = client.convert(np.array([[1, 2, 3] + list(np.diag([1.0, 2.0, 3.0]).ravel())]),
                         "vec:world+cov:world@ned", "vec:world+cov:world@ros")
    np.testing.assert_array_equal(out[0, 3:].reshape(3, 3), np.diag([2.0, 1.0, 3.0]))
