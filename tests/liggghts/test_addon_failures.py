"""Failures of add-on runs are never silent (tests/decks/in.addon_wall): a degenerate mesh triangle stops the
run with a message naming it, and the wall solver counters are summed over all ranks. Non-finite and escaped
particles are fix check/particles' (tests/liggghts/test_guard.py, for every model)."""

import re

import numpy as np
from stl import mesh as stlmesh

from conftest import DECKS

DECK = DECKS / "in.addon_wall"


def output(proc):
    return proc.stdout + proc.stderr


def test_degenerate_mesh_triangle_is_refused_when_the_mesh_is_read(liggghts, tmp_path):
    half = 0.02
    corners = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]], float)
    collinear = np.array([[0.005, -0.005, 0], [0.006, -0.005, 0], [0.007, -0.005, 0]])
    mesh = stlmesh.Mesh(np.zeros(3, dtype=stlmesh.Mesh.dtype))
    mesh.vectors[0], mesh.vectors[1], mesh.vectors[2] = corners[[0, 1, 2]], corners[[0, 2, 3]], collinear
    mesh.save(str(tmp_path / "sliver.stl"))
    proc = liggghts(DECK, check=False, mesh=1, meshfile=tmp_path / "sliver.stl", steps=10, out=tmp_path / "w.txt")
    assert proc.returncode != 0
    assert "Mesh cad: element 2 (line 3 of the file) is degenerate (edge lengths 0.001 0.001 0.002)" in output(proc)


def test_wall_counters_are_summed_over_all_ranks(liggghts, tmp_path):
    counts = {}
    for np_ranks in (1, 2):
        proc = liggghts(DECK, np=np_ranks, px=0.005, py=0.005, steps=3000, out=tmp_path / f"w{np_ranks}.txt")
        match = re.search(
            r"surface superquadric/midway, walls \(sum over (\d+) ranks\): (\d+) wall contact solves", proc.stdout
        )
        assert match, proc.stdout[-1500:]
        assert int(match.group(1)) == np_ranks
        counts[np_ranks] = int(match.group(2))
    print(f"\nwall contact solves: np 1 {counts[1]}, np 2 {counts[2]} (the particle lives on rank 1)")
    assert counts[1] > 0 and counts[2] == counts[1]
