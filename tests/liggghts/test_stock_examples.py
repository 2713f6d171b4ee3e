"""A stock user sees the same digits: LIGGGHTS's own example decks (tests/stock_examples/examples.py), run on
this patched build, print the thermo tables that a stock build printed (checked in, 15 significant digits)."""

import pandas as pd
import pytest

from conftest import LIGGGHTS
from stock_examples import examples


@pytest.mark.parametrize("name", sorted(examples.EXAMPLES))
def test_the_example_deck_prints_the_stock_builds_digits(name, tmp_path):
    if not (examples.TUTORIALS / examples.EXAMPLES[name].deck).exists():
        pytest.fail(f"{examples.TUTORIALS} is missing: run `make liggghts` first")
    reference = examples.read_reference(name)
    new = examples.run_example(name, LIGGGHTS, tmp_path)
    assert list(new.columns) == list(reference.columns)
    assert len(new) == len(reference), f"{len(new)} thermo rows, the stock build printed {len(reference)}"
    differs = (new != reference).any(axis=1)
    assert not differs.any(), (
        "rows that differ from the stock build:\n"
        + pd.concat({"patched": new[differs], "stock": reference[differs]}, axis=1).head(5).to_string()
    )


def test_the_deck_edits_drop_dumps_and_print_every_digit():
    original = (examples.TUTORIALS / examples.EXAMPLES["contact_models_new"].deck).read_text()
    deck = examples.edited_deck(examples.EXAMPLES["contact_models_new"])
    commands = [line.split()[0] for line in deck.splitlines() if line.split()]
    assert "dump" not in commands and "shell" not in commands
    assert commands.count("thermo_modify") == original.count("thermo_modify") + 1
    assert "thermo_modify format float %.15g" in deck
    assert "run 25000 upto" in deck and "50000" not in deck


def test_an_edit_that_no_longer_matches_the_deck_is_refused():
    broken = examples.Example("packing/in.packing", shorten=((r"run\s+999999", "run 1"),))
    with pytest.raises(ValueError, match="matched 0 times"):
        examples.edited_deck(broken)


def test_a_log_without_thermo_is_refused():
    with pytest.raises(ValueError, match="no thermo block"):
        examples.thermo_tables("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\nTotal wall time: 0:00:01\n")
