"""docs/reproduction.md and docs/repro/ are rebuilt from the kept runs alone: `python -m mk.repro
aggregate` on a fresh clone gives the committed page, tables and figures (no LIGGGHTS run)."""

import shutil

import pandas as pd
import pytest

from mk import repro_report

REPO = repro_report.Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
TABLES = ("results.csv", "rate_statistics.csv", "stiffness.csv", "cost.csv")


@pytest.fixture(scope="module")
def rebuilt(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro")
    page = out / "reproduction.md"
    shutil.copy(DOCS / "reproduction.md", page)
    decided = repro_report.aggregate(DOCS / "repro" / "runs", out, page)
    return out, page, decided


def test_the_committed_page_is_what_the_kept_runs_give(rebuilt):
    _, page, _ = rebuilt
    assert page.read_text() == (DOCS / "reproduction.md").read_text(), (
        "docs/reproduction.md is stale: run `python -m mk.repro aggregate` and commit it"
    )


@pytest.mark.parametrize("name", TABLES + ("claims.csv",))
def test_the_committed_tables_are_what_the_kept_runs_give(rebuilt, name):
    out, _, decided = rebuilt
    if name == "claims.csv" and all(value is None for value in decided["E"].values()):
        assert not (out / name).exists() and not (DOCS / "repro" / name).exists(), "no verdicts before E is chosen"
        return
    pd.testing.assert_frame_equal(pd.read_csv(out / name), pd.read_csv(DOCS / "repro" / name))


def test_every_committed_figure_is_rebuilt_and_no_other(rebuilt):
    out, _, decided = rebuilt
    committed = sorted(path.name for path in (DOCS / "repro").glob("*.png"))
    assert sorted(decided["figures"]) == committed
    assert all((out / name).stat().st_size > 0 for name in committed)


def test_every_kept_run_has_what_the_analysis_reads(rebuilt):
    out, _, decided = rebuilt
    results = pd.read_csv(out / "results.csv")
    assert len(results) == decided["runs"] == len(list((DOCS / "repro" / "runs").glob("*/result.json")))
    assert results["cpu_time_s"].gt(0).all() and results["build"].notna().all()
    assert results["at_rest"].eq(1).all(), "every bed came to rest before its rotation"


def test_a_page_without_a_block_is_refused_by_name():
    with pytest.raises(ValueError, match="no <!-- generated:claims --> block"):
        repro_report.fill_page("text", {"claims": "x"})
