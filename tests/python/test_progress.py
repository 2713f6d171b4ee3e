"""postprocess.progress reads the decks' progress lines (inputs/lib/progress.in)."""

import pytest

from postprocess.progress import read_progress

SCREEN = """\
rotate: steps 0 to 18071
rotate: step, % of the stage, s into it, minutes left (estimate), particles, kinetic energies
    Step        percent        t_stage        eta_min    Atoms       ke_trans         ke_rot
rotate:         0   0.0 % t   0.0000 s ETA    -1.0 min atoms     60 E_t 1.1786e-06 J E_r 7.3785e-07 J
rotate:      2000  11.1 % t   0.0332 s ETA    12.5 min atoms     60 E_t 7.9300e-06 J E_r 1.7193e-07 J
Loop time of 0.4555 on 1 procs for 6024 steps with 60 atoms
settle:      8000  65.6 % t   0.0328 s ETA     0.0 min atoms    999 E_t 1.7356e+02 J E_r 1.0417e-06 J
    12000  66.4 0.1992 0.0 60 1.6391e-06 1.6409e-06
"""


def test_progress_lines_become_a_table_with_their_units_stripped():
    table = read_progress(SCREEN)
    assert list(table["stage"]) == ["rotate", "rotate", "settle"]
    assert list(table["step"]) == [0, 2000, 8000]
    assert table["eta_min"].tolist() == [-1.0, 12.5, 0.0]
    assert table["atoms"].tolist() == [60, 60, 999]
    assert table["ke_trans"].iloc[2] == pytest.approx(173.56)
    assert table["ke_rot"].iloc[0] == pytest.approx(7.3785e-07)
    assert table["t"].iloc[1] == pytest.approx(0.0332)


def test_text_without_progress_lines_gives_an_empty_table_of_the_same_columns():
    table = read_progress("Step KinEng\n 100 0.5\n")
    assert table.empty
    assert list(table.columns) == ["stage", "step", "percent", "t", "eta_min", "atoms", "ke_trans", "ke_rot"]
    assert str(table["ke_rot"].dtype) == "float64"
