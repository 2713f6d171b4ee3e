#!/usr/bin/env python3
"""Generate an STL triangle mesh of a cylindrical drum for LIGGGHTS.

Geometry (SI units, metres)
---------------------------
* The drum axis is the z axis through the origin.
* The lateral shell is a regular N-gon prism of nominal radius R = D/2
  running from z = 0 to z = L exactly (optionally split into
  ``--axial-segments`` rings so long drums do not get sliver triangles).
* Polygon vertex k sits at angle theta_k = 2*pi*k/N (vertex 0 on +x).
* ``--caps both`` adds two flat end discs, each a triangle fan around a
  centre vertex on the axis (N triangles per cap, apex angle 2*pi/N).

Inscribed vs circumscribed polygon
----------------------------------
Default (inscribed): the vertices lie ON the circle of radius R and the
flat facets lie inside it, their mid-lines at the apothem R*cos(pi/N).
No part of the wall is farther than R from the axis; all deviations are
inward, up to the sagitta R*(1-cos(pi/N)) at the facet mid-lines. The
cross-section area is short of pi R^2 by about 2 pi^2/(3 N^2) (relative).

``--circumscribe``: the vertices lie at R/cos(pi/N), so every facet is
tangent to the circle of radius R along its mid-line. The minimum wall
distance from the axis is then exactly R: the analytic cylinder lies
entirely inside the mesh, and a particle touching a facet centre sits
exactly where it would against the analytic cylinder. All deviations are
outward, up to R*(1/cos(pi/N)-1) at the vertices, and the area error is
+pi^2/(3 N^2), half the size of the inscribed one. For contact distance
at the facets and for the enclosed area (fill level) the circumscribed
polygon is the closer match to an analytic cylinder of radius R.

Tradeoff: the vertices are the points farthest from the axis, so a
particle at rest at the bottom of the drum settles into a vertex, where
it touches two facets. There, a sphere of radius r has its centre at
(apothem - r)/cos(pi/N) from the axis. Inscribed this gives R - r/cos(pi/N),
within r*(1/cos(pi/N)-1) of the analytic R - r, which is nearly exact.
Circumscribed it gives (R - r)/cos(pi/N), about one sagitta too far out.
With LIGGGHTS 3.8.0, D=0.2 m, N=96 and r=4 mm, the measured resting
centre radius was 0.0959987 m inscribed and 0.0960522 m circumscribed;
the analytic value is 0.096 m plus the elastic overlap of about 8e-7 m.
Either way the error is at most about one sagitta. For N=96 that is
5.4e-4 R, i.e. 54 um for D=0.2 m, far below a particle radius.

"Sagitta" here is always the maximum radial deviation of the polygon from
the nominal circle: r_v*(1-cos(pi/N)) with r_v the vertex radius, i.e.
R*(1-cos(pi/N)) inscribed and R*(1/cos(pi/N)-1) circumscribed.
``--max-sagitta S`` picks the smallest N >= 3 with sagitta <= S.

Normal / winding convention
---------------------------
Every triangle's vertex order is counter-clockwise when seen from INSIDE
the drum, so the right-hand-rule normal (v1-v0) x (v2-v0) -- the one
LIGGGHTS computes, it ignores the stored normal -- points into the drum:
towards the axis on the shell, +z on the bottom cap (z=0), -z on the top
cap (z=L).  The stored facet normals are the same vectors, normalised.
All shared vertices are bit-identical, so with ``--caps both`` the mesh is
closed and every edge is used exactly twice, once in each direction.

Output: ASCII STL written with Python's shortest round-trip float repr,
so z = L is written exactly as given and matches a periodic box [0, L]
in a LIGGGHTS deck. (numpy-stl's own ASCII writer goes through float32;
it writes 0.05 as 0.0500000007, and LIGGGHTS then warns "Not all nodes of
fix mesh inside simulation box".) The other option is binary STL via
numpy-stl, in float32, with z rounded towards the inside of [0, L].
``--format auto`` (default) writes ASCII unless that exceeds 200 kB. The
--check step and the tests reload files with numpy-stl's ``Mesh``.
"""

from __future__ import annotations

import argparse
import io
import math
import os
import sys

import numpy as np
from stl import Mode
from stl import mesh as stl_mesh

ASCII_LIMIT_BYTES = 200_000
# LIGGGHTS 3.8.0 (surface_mesh_I.h): smallest triangle angle soft limit
# 0.5 deg (warning), hard limit acos(0.9999995) ~ 0.0573 deg (fatal).
LIGGGHTS_SOFT_MIN_ANGLE_DEG = 0.5
LIGGGHTS_HARD_MIN_ANGLE_DEG = math.degrees(math.acos(0.9999995))
MAX_SEGMENTS = 100_000
CAP_CHOICES = ("none", "both", "bottom", "top")


class DrumError(ValueError):
    """Invalid drum parameters."""


# --------------------------------------------------------------------------
# geometry helpers
# --------------------------------------------------------------------------

def vertex_radius(radius: float, segments: int, circumscribe: bool) -> float:
    """Radius of the polygon vertices."""
    return radius / math.cos(math.pi / segments) if circumscribe else radius


def apothem(radius: float, segments: int, circumscribe: bool) -> float:
    """Distance of the facet mid-lines from the axis (minimum wall distance)."""
    return radius if circumscribe else radius * math.cos(math.pi / segments)


def sagitta(radius: float, segments: int, circumscribe: bool = False) -> float:
    """Maximum radial deviation between the polygon and the circle R."""
    return vertex_radius(radius, segments, circumscribe) * (1.0 - math.cos(math.pi / segments))


def polygon_area(radius: float, segments: int, circumscribe: bool = False) -> float:
    """Analytic area of the cross-section polygon."""
    if circumscribe:
        return segments * radius ** 2 * math.tan(math.pi / segments)
    return 0.5 * segments * radius ** 2 * math.sin(2.0 * math.pi / segments)


def segments_for_sagitta(radius: float, max_sagitta: float, circumscribe: bool = False) -> int:
    """Smallest N >= 3 whose sagitta is <= max_sagitta."""
    if not (radius > 0 and math.isfinite(radius)):
        raise DrumError(f"radius must be a positive finite number, got {radius!r}")
    if not (max_sagitta > 0 and math.isfinite(max_sagitta)):
        raise DrumError(f"--max-sagitta must be a positive finite number, got {max_sagitta!r}")
    x = max_sagitta / radius
    if circumscribe:
        c = 1.0 / (1.0 + x)            # need cos(pi/N) >= c
    else:
        c = 1.0 - x
    if c <= math.cos(math.pi / 3):
        n = 3
    else:
        n = max(3, math.ceil(math.pi / math.acos(c)))
    # guard against rounding in acos / ceil
    while n > 3 and sagitta(radius, n - 1, circumscribe) <= max_sagitta:
        n -= 1
    while sagitta(radius, n, circumscribe) > max_sagitta:
        n += 1
    if n > MAX_SEGMENTS:
        raise DrumError(
            f"--max-sagitta {max_sagitta:g} m needs {n} segments (> {MAX_SEGMENTS}); "
            "use a larger sagitta")
    return n


def validate(diameter: float, length: float, segments: int, axial_segments: int = 1,
             caps: str = "none") -> None:
    if not (math.isfinite(diameter) and diameter > 0):
        raise DrumError(f"diameter D must be > 0 (metres), got {diameter!r}")
    if not (math.isfinite(length) and length > 0):
        raise DrumError(f"length L must be > 0 (metres), got {length!r}")
    if segments < 3:
        raise DrumError(f"--segments must be >= 3, got {segments}")
    if segments > MAX_SEGMENTS:
        raise DrumError(f"--segments must be <= {MAX_SEGMENTS}, got {segments}")
    if axial_segments < 1:
        raise DrumError(f"--axial-segments must be >= 1, got {axial_segments}")
    if caps not in CAP_CHOICES:
        raise DrumError(f"--caps must be one of {', '.join(CAP_CHOICES)}, got {caps!r}")


def build_triangles(diameter: float, length: float, segments: int,
                    circumscribe: bool = False, caps: str = "none",
                    axial_segments: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Return (triangles (M,3,3) float64, part (M,) int: 0 shell, 1 bottom, 2 top)."""
    validate(diameter, length, segments, axial_segments, caps)
    n = segments
    rv = vertex_radius(0.5 * diameter, n, circumscribe)
    theta = 2.0 * math.pi * np.arange(n) / n
    x = rv * np.cos(theta)
    y = rv * np.sin(theta)
    tiny = 1e-14 * rv                      # e.g. cos(pi/2) -> exactly 0
    x[np.abs(x) < tiny] = 0.0
    y[np.abs(y) < tiny] = 0.0
    z = np.linspace(0.0, length, axial_segments + 1)   # z[-1] == length exactly

    k = np.arange(n)
    k1 = (k + 1) % n                       # wrap-around reuses vertex 0 exactly
    tris = []
    parts = []
    for j in range(axial_segments):
        b0 = np.stack([x[k], y[k], np.full(n, z[j])], axis=1)
        b1 = np.stack([x[k1], y[k1], np.full(n, z[j])], axis=1)
        t0 = np.stack([x[k], y[k], np.full(n, z[j + 1])], axis=1)
        t1 = np.stack([x[k1], y[k1], np.full(n, z[j + 1])], axis=1)
        # quad (b0, b1, t1, t0); seen from the axis these orders are CCW,
        # so (v1-v0)x(v2-v0) points to -r (inward).
        lower = np.stack([b0, t1, b1], axis=1)
        upper = np.stack([b0, t0, t1], axis=1)
        tris.append(np.stack([lower, upper], axis=1).reshape(-1, 3, 3))   # quad by quad
        parts += [0] * (2 * n)
    if caps in ("both", "bottom"):
        c = np.zeros((n, 3))
        r0 = np.stack([x[k], y[k], np.zeros(n)], axis=1)
        r1 = np.stack([x[k1], y[k1], np.zeros(n)], axis=1)
        tris.append(np.stack([c, r0, r1], axis=1))          # normal +z
        parts += [1] * n
    if caps in ("both", "top"):
        c = np.tile([0.0, 0.0, length], (n, 1))
        r0 = np.stack([x[k], y[k], np.full(n, length)], axis=1)
        r1 = np.stack([x[k1], y[k1], np.full(n, length)], axis=1)
        tris.append(np.stack([c, r1, r0], axis=1))          # normal -z
        parts += [2] * n
    return np.concatenate(tris, axis=0), np.asarray(parts, dtype=int)


def unit_normals(tris: np.ndarray) -> np.ndarray:
    nrm = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    return nrm / np.linalg.norm(nrm, axis=1)[:, None]


def min_angle_deg(tris: np.ndarray) -> float:
    best = 180.0
    for i in range(3):
        a = tris[:, (i + 1) % 3] - tris[:, i]
        b = tris[:, (i + 2) % 3] - tris[:, i]
        cosang = np.einsum("ij,ij->i", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
        best = min(best, float(np.degrees(np.arccos(np.clip(cosang, -1.0, 1.0))).min()))
    return best


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------

def _fmt(v: float) -> str:
    v = float(v) + 0.0                     # -0.0 -> 0.0
    return repr(v)


def ascii_stl_bytes(tris: np.ndarray, name: str) -> bytes:
    """ASCII STL with shortest round-trip doubles (LIGGGHTS reads doubles)."""
    nrm = unit_normals(tris)
    nrm[np.abs(nrm) < 1e-15] = 0.0
    out = io.StringIO()
    out.write(f"solid {name}\n")
    for t, n in zip(tris, nrm, strict=True):
        out.write(f"facet normal {_fmt(n[0])} {_fmt(n[1])} {_fmt(n[2])}\n  outer loop\n")
        for v in t:
            out.write(f"    vertex {_fmt(v[0])} {_fmt(v[1])} {_fmt(v[2])}\n")
        out.write("  endloop\nendfacet\n")
    out.write(f"endsolid {name}\n")
    return out.getvalue().encode("ascii")


def to_numpy_stl(tris: np.ndarray, name: str, length: float) -> stl_mesh.Mesh:
    """numpy-stl Mesh (float32).  z is rounded towards the inside of [0, L]
    so no node ends up outside a LIGGGHTS box whose z extent is [0, L]."""
    data = np.zeros(len(tris), dtype=stl_mesh.Mesh.dtype)
    v32 = tris.astype(np.float32)
    zz = v32[:, :, 2]
    too_high = zz.astype(np.float64) > length
    zz[too_high] = np.nextafter(np.float32(length), np.float32(0.0))
    zz[zz < 0] = 0.0
    data["vectors"] = v32
    m = stl_mesh.Mesh(data, calculate_normals=False, name=name)
    m.normals[:] = unit_normals(v32.astype(np.float64)).astype(np.float32)
    return m


def write_stl(tris: np.ndarray, path: str, fmt: str, name: str, length: float) -> str:
    """Write tris to path; returns the format actually used."""
    ascii_data = None
    if fmt in ("ascii", "auto"):
        ascii_data = ascii_stl_bytes(tris, name)
        if fmt == "auto":
            fmt = "ascii" if len(ascii_data) <= ASCII_LIMIT_BYTES else "binary"
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        if fmt == "ascii":
            with open(tmp, "wb") as fh:
                fh.write(ascii_data)
        else:
            m = to_numpy_stl(tris, name, length)
            with open(tmp, "wb") as fh:
                # header must not start with "solid" (LIGGGHTS/numpy-stl
                # would treat the file as ASCII); numpy-stl's does not.
                m.save(path, fh=fh, mode=Mode.BINARY, update_normals=False)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return fmt


# --------------------------------------------------------------------------
# check
# --------------------------------------------------------------------------

def check_stl(path: str, diameter: float, length: float, segments: int,
              circumscribe: bool = False, caps: str = "none",
              axial_segments: int = 1) -> list[str]:
    """Reload path with numpy-stl and verify it; returns a list of problems."""
    errs: list[str] = []
    m = stl_mesh.Mesh.from_file(path, calculate_normals=False)
    tris = np.asarray(m.vectors, dtype=np.float64)
    stored = np.asarray(m.normals, dtype=np.float64)
    n = segments
    R = 0.5 * diameter
    rv = vertex_radius(R, n, circumscribe)
    tol = 2e-6 * max(R, length)            # float32 round-off is ~1e-8 relative
    ncap = {"none": 0, "both": 2, "bottom": 1, "top": 1}[caps]
    expect = 2 * n * axial_segments + ncap * n
    if len(tris) != expect:
        errs.append(f"triangle count {len(tris)} != expected {expect}")
        return errs

    cross = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    if np.any(area2 <= 0):
        errs.append(f"{int(np.sum(area2 <= 0))} degenerate triangles")
        return errs
    geo = cross / area2[:, None]
    snorm = np.linalg.norm(stored, axis=1)
    if np.any(np.abs(snorm - 1) > 1e-5):
        errs.append("stored facet normals are not unit vectors")
    elif np.any(np.einsum("ij,ij->i", geo, stored) < 1 - 1e-5):
        errs.append("stored normals disagree with the vertex-order (right-hand) normals")

    amin = min_angle_deg(tris)
    if amin < LIGGGHTS_HARD_MIN_ANGLE_DEG:
        errs.append(f"smallest triangle angle {amin:.3g} deg is below the LIGGGHTS hard "
                    f"limit {LIGGGHTS_HARD_MIN_ANGLE_DEG:.3g} deg")

    z = tris[:, :, 2]
    if z.min() < -tol or z.max() > length + tol:
        errs.append(f"z range [{z.min():.9g}, {z.max():.9g}] outside [0, {length:g}]")
    if abs(z.min()) > tol or abs(z.max() - length) > tol:
        errs.append(f"z range [{z.min():.9g}, {z.max():.9g}] does not span [0, {length:g}]")

    flat = np.ptp(z, axis=1) <= tol
    is_cap = flat & (np.abs(geo[:, 2]) > 1 - 1e-6)
    shell = ~is_cap
    if int(shell.sum()) != 2 * n * axial_segments:
        errs.append(f"{int(shell.sum())} shell triangles, expected {2 * n * axial_segments}")
    # shell: every vertex on radius rv, normal pointing to the axis
    rs = np.hypot(tris[shell][:, :, 0], tris[shell][:, :, 1])
    if np.any(np.abs(rs - rv) > tol):
        errs.append(f"shell vertex radius in [{rs.min():.9g}, {rs.max():.9g}], expected {rv:.9g}")
    cen = tris[shell].mean(axis=1)
    radial = cen[:, :2] / np.linalg.norm(cen[:, :2], axis=1)[:, None]
    dots = np.einsum("ij,ij->i", geo[shell][:, :2], radial)
    if np.any(dots >= 0):
        errs.append(f"{int(np.sum(dots >= 0))} shell normals do not point towards the axis")
    elif np.any(np.abs(geo[shell][:, 2]) > 1e-5) or np.any(dots > -math.cos(math.pi / n) + 1e-5):
        errs.append("shell normals are not radial")
    # caps: +z at z=0, -z at z=L, rim vertices at rv or centre on the axis
    zc = z[is_cap].mean(axis=1)
    bottom = is_cap.copy()
    bottom[is_cap] = zc < 0.5 * length
    top = is_cap & ~bottom
    want_b = caps in ("both", "bottom")
    want_t = caps in ("both", "top")
    if int(bottom.sum()) != (n if want_b else 0) or int(top.sum()) != (n if want_t else 0):
        errs.append(f"cap triangles: {int(bottom.sum())} bottom, {int(top.sum())} top "
                    f"for --caps {caps}")
    if np.any(geo[bottom][:, 2] < 0) or np.any(geo[top][:, 2] > 0):
        errs.append("cap normals do not point into the drum")
    if is_cap.any():
        rc = np.hypot(tris[is_cap][:, :, 0], tris[is_cap][:, :, 1])
        if np.any((np.abs(rc - rv) > tol) & (rc > tol)):
            errs.append("cap vertices neither on the rim nor on the axis")

    # topology: bit-identical vertices -> ids, directed edges
    verts, ids = np.unique(tris.reshape(-1, 3), axis=0, return_inverse=True)
    ids = ids.reshape(-1, 3)
    directed = np.concatenate([ids[:, [0, 1]], ids[:, [1, 2]], ids[:, [2, 0]]])
    _, dcount = np.unique(directed, axis=0, return_counts=True)
    if np.any(dcount > 1):
        errs.append(f"{int(np.sum(dcount > 1))} directed edges used twice "
                    "(inconsistent winding or non-manifold)")
    und, ucount = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    if np.any(ucount > 2):
        errs.append(f"{int(np.sum(ucount > 2))} edges shared by more than two triangles")
    boundary = und[ucount == 1]
    n_open_ends = 2 - ncap
    if len(boundary) != n_open_ends * n:
        errs.append(f"{len(boundary)} boundary edges, expected {n_open_ends * n} "
                    f"({'closed mesh' if n_open_ends == 0 else 'open rim(s)'})")
    else:
        bz = verts[boundary][:, :, 2]
        on_rim = (np.abs(bz) <= tol) | (np.abs(bz - length) <= tol)
        if not np.all(on_rim):
            errs.append("boundary edges found away from the open drum ends")
    euler = len(verts) - len(und) + len(tris)
    want_euler = {0: 2, 1: 1, 2: 0}[n_open_ends]
    if euler != want_euler:
        errs.append(f"Euler characteristic {euler} != {want_euler}")

    # cross-section area of the z=0 polygon vs analytic
    ring = verts[(np.abs(verts[:, 2]) <= tol) & (np.hypot(verts[:, 0], verts[:, 1]) > tol)]
    if len(ring) != n:
        errs.append(f"{len(ring)} vertices on the z=0 ring, expected {n}")
    else:
        ang = np.arctan2(ring[:, 1], ring[:, 0])
        p = ring[np.argsort(ang)]
        a = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        a_ref = polygon_area(R, n, circumscribe)
        if abs(a - a_ref) > 1e-5 * a_ref:
            errs.append(f"cross-section area {a:.9g} != analytic polygon area {a_ref:.9g}")
    if ncap == 2:
        vol = float(np.einsum("ij,ij->i", tris[:, 0], np.cross(tris[:, 1], tris[:, 2])).sum()) / 6.0
        v_ref = polygon_area(R, n, circumscribe) * length
        if vol >= 0:
            errs.append("signed volume is >= 0: normals point outwards")
        elif abs(-vol - v_ref) > 1e-5 * v_ref:
            errs.append(f"enclosed volume {-vol:.9g} != analytic {v_ref:.9g}")
    return errs


# --------------------------------------------------------------------------
# CLI
# --------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="make_drum.py",
        description="Write an STL of a cylindrical drum (axis = z axis, shell from z=0 to z=L, "
                    "normals pointing INTO the drum) for LIGGGHTS fix mesh/surface. Units: metres.",
        epilog="Example: make_drum.py -D 0.2 -L 0.02 --segments 96 --caps both "
               "-o drum_D200_L20.stl --check")
    p.add_argument("-D", "--diameter", type=float, required=True, help="drum diameter D [m] (> 0)")
    p.add_argument("-L", "--length", type=float, required=True,
                   help="drum length L [m] (> 0); the shell spans z in [0, L]")
    p.add_argument("-o", "--output", required=True, help="output STL path")
    res = p.add_mutually_exclusive_group()
    res.add_argument("-n", "--segments", type=int, default=None,
                     help="number of facets around the circumference (>= 3, default 96)")
    res.add_argument("--max-sagitta", type=float, default=None, metavar="S",
                     help="choose the smallest N whose sagitta (max radial deviation of the "
                          "polygon from the circle R) is <= S [m]")
    p.add_argument("--axial-segments", type=int, default=1, metavar="M",
                   help="split the shell into M rings along z (default 1)")
    p.add_argument("--circumscribe", action="store_true",
                   help="facets tangent to the circle R (vertices at R/cos(pi/N)) instead of "
                        "vertices on the circle (inscribed, default)")
    p.add_argument("--caps", choices=CAP_CHOICES, default="none",
                   help="end caps as triangle fans: none (default), both, bottom (z=0), top (z=L)")
    p.add_argument("--format", choices=("auto", "ascii", "binary"), default="auto",
                   help=f"STL flavour; auto = ASCII unless larger than {ASCII_LIMIT_BYTES} bytes")
    p.add_argument("--name", default=None, help="solid name (default: output file stem)")
    p.add_argument("--check", action="store_true",
                   help="reload the written file and verify normals, closedness, radius, area")
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if not (math.isfinite(args.diameter) and args.diameter > 0):
            raise DrumError(f"diameter D must be > 0 (metres), got {args.diameter!r}")
        R = 0.5 * args.diameter
        if args.max_sagitta is not None:
            n = segments_for_sagitta(R, args.max_sagitta, args.circumscribe)
        else:
            n = 96 if args.segments is None else args.segments
        validate(args.diameter, args.length, n, args.axial_segments, args.caps)
    except DrumError as exc:
        parser.error(str(exc))                 # exit status 2, message on stderr

    tris, parts = build_triangles(args.diameter, args.length, n, args.circumscribe,
                                  args.caps, args.axial_segments)
    amin = min_angle_deg(tris)
    if amin < LIGGGHTS_HARD_MIN_ANGLE_DEG:
        parser.error(f"smallest triangle angle {amin:.3g} deg is below the LIGGGHTS hard limit "
                     f"({LIGGGHTS_HARD_MIN_ANGLE_DEG:.3g} deg); change --segments/--axial-segments")
    if amin < LIGGGHTS_SOFT_MIN_ANGLE_DEG:
        print(f"make_drum.py: warning: smallest triangle angle {amin:.3g} deg is below the "
              f"LIGGGHTS soft limit ({LIGGGHTS_SOFT_MIN_ANGLE_DEG} deg)", file=sys.stderr)
    name = args.name or os.path.splitext(os.path.basename(args.output))[0]
    try:
        fmt = write_stl(tris, args.output, args.format, name, args.length)
    except OSError as exc:
        print(f"make_drum.py: error: cannot write {args.output}: {exc}", file=sys.stderr)
        return 1
    s = sagitta(R, n, args.circumscribe)
    print(f"{args.output}: {len(tris)} triangles ({int(np.sum(parts == 0))} shell + "
          f"{int(np.sum(parts != 0))} caps), {fmt}, D={args.diameter:g} m, L={args.length:g} m, "
          f"N={n} {'circumscribed' if args.circumscribe else 'inscribed'}, "
          f"r_vertex={vertex_radius(R, n, args.circumscribe):.9g} m, "
          f"r_min={apothem(R, n, args.circumscribe):.9g} m, sagitta={s:.4g} m, "
          f"min angle={amin:.3g} deg")
    if args.check:
        errs = check_stl(args.output, args.diameter, args.length, n, args.circumscribe,
                         args.caps, args.axial_segments)
        if errs:
            for e in errs:
                print(f"make_drum.py: check FAILED: {e}", file=sys.stderr)
            return 1
        print(f"check OK: {args.output} ({'closed' if args.caps == 'both' else 'open'}, "
              "consistent winding, inward normals)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
