"""tests/gold/scenes.py's comparison: a value moved beyond its quantity's tolerance is named, one within
it passes, and a changed layout is refused (no LIGGGHTS run)."""

import pandas as pd
import pytest

from gold import scenes


def table(**changes):
    rows = dict(step=[0, 100], z1=[0.001, 0.002], vz1=[0.5, 0.4], wx1=[0.0, 3.0], fz1=[0.0, -0.1], mass=[1e-4, 1e-4])
    rows.update(changes)
    return pd.DataFrame(rows)


def test_a_value_beyond_its_tolerance_is_named_and_one_within_passes():
    gold = table()
    assert scenes.differences(table(), gold, scenes.TOLERANCES) == []
    assert scenes.differences(table(z1=[0.001, 0.002 * (1 + 1e-10)]), gold, scenes.TOLERANCES) == []
    moved = scenes.differences(table(fz1=[0.0, -0.1001]), gold, scenes.TOLERANCES)
    assert len(moved) == 1 and moved[0].startswith("fz1: row 1 is -0.1001")


def test_a_changed_layout_is_refused():
    moved = scenes.differences(table().drop(columns="wx1"), table(), scenes.TOLERANCES)
    assert moved and moved[0].startswith("layout:")


def test_every_column_of_every_gold_file_has_a_tolerance():
    for name in scenes.SCENES:
        for column in pd.read_csv(scenes.gold_path(name)).columns:
            assert scenes.quantity(column) in scenes.TOLERANCES, (name, column)
    with pytest.raises(ValueError, match="no tolerance for column 'q'"):
        scenes.quantity("q")
