"""Add-on contact model against walls: a spheroid at rest on a primitive zplane and on an STL plane
carries its weight (tests/decks/in.addon_wall)."""
import math

import numpy as np
import pandas as pd
import pytest
from stl import mesh as stlmesh

from conftest import DECKS

E, NU, G = 1e7, 0.3, 9.81
ESTAR = E / (2 * (1 - NU**2))
A, C = 0.002, 0.004


def write_plane(path, half=0.02):
    corners = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]], float)
    plane = stlmesh.Mesh(np.zeros(2, dtype=stlmesh.Mesh.dtype))
    plane.vectors[0] = corners[[0, 1, 2]]
    plane.vectors[1] = corners[[0, 2, 3]]
    plane.save(str(path))


@pytest.mark.parametrize("wall", ["primitive", "mesh"])
def test_spheroid_resting_on_plane_carries_its_weight(liggghts, tmp_path, wall):
    variables = dict(out=tmp_path / "wall.txt")
    if wall == "mesh":
        write_plane(tmp_path / "plane.stl")
        variables.update(mesh=1, meshfile=tmp_path / "plane.stl")
    liggghts(DECKS / "in.addon_wall", **variables)
    rows = pd.read_csv(tmp_path / "wall.txt", sep=r"\s+", header=0)  # fix print's title: step z vz fz mass
    last = rows.iloc[-1]
    weight = last["mass"] * G
    # lying on its side: the lowest point is on the equator, principal curvatures 1/a and a/c^2
    radius = 2.0 / (1.0 / A + A / C**2)
    overlap = A - last.z
    hertz = 4.0 / 3.0 * ESTAR * math.sqrt(radius) * overlap**1.5
    print(f"\n{wall}: overlap {overlap:.6e} m, Hertz force {hertz:.6e} N, weight {weight:.6e} N, "
          f"relative difference {hertz / weight - 1:.2e}, residual force {last.fz:.2e} N")
    assert abs(last.vz) < 1e-6
    assert abs(last.fz) < 1e-3 * weight
    assert hertz == pytest.approx(weight, rel=1e-3)


@pytest.mark.xfail(strict=True, reason="known, inherited from stock detection: resolveTriSuperquadricContact reports a "
                   "full face contact for each of two coplanar triangles whose shared edge carries the lowest point, "
                   "so the weight is carried twice over (stock surface superquadric does the same)")
def test_spheroid_resting_on_shared_mesh_edge_carries_its_weight_once(liggghts, tmp_path):
    write_plane(tmp_path / "plane.stl")  # the two triangles share the diagonal x = y
    liggghts(DECKS / "in.addon_wall", mesh=1, meshfile=tmp_path / "plane.stl", px=0, py=0, out=tmp_path / "wall.txt")
    last = pd.read_csv(tmp_path / "wall.txt", sep=r"\s+", header=0).iloc[-1]
    radius = 2.0 / (1.0 / A + A / C**2)
    hertz = 4.0 / 3.0 * ESTAR * math.sqrt(radius) * (A - last.z) ** 1.5
    print(f"\nshared edge: Hertz force of one contact / weight = {hertz / (last['mass'] * G):.4f}")
    assert hertz == pytest.approx(last["mass"] * G, rel=1e-3)
