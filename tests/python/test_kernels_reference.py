"""Superquadric midway kernels against an independent scipy reference on 10,000 random pairs.

The kernel (liggghts_src_patch/addon/kernels/superquadric_midway_kernels.h, via build/tests-cpp/sq_contact_cli)
solves Wang & Ji eqs. 2-3 by Newton. The reference (superquadric_reference.py: SLSQP on
min max(G_i, G_j), Levenberg-Marquardt polish, brentq for the surface points) shares only the definitions.

Pairs: semi-axis ratio c/a in [0.25, 4] (log-uniform), b/a in [0.75, 1.33], 70 % general blockiness
n1, n2 in [2, 8], 25 % ellipsoids, 5 % spheres, sizes within a factor 2, uniform random orientations,
placed touching along a random direction and pushed together by 0.1-10 % of the smaller
volume-equivalent radius. Fixed seed.
"""

import math
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from superquadric_reference import Particle, compute_reference, random_unit

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "build" / "tests-cpp" / "sq_contact_cli"
N_PAIRS = 10_000
SEED = 20191234


# ------------------------------------------------------------------ pairs
def random_shape(rng):
    a = rng.uniform(0.5, 2.0)
    kind = rng.uniform()
    if kind < 0.05:
        return (a, a, a), 2.0, 2.0
    c = a * math.exp(rng.uniform(math.log(0.25), math.log(4.0)))
    b = a * math.exp(rng.uniform(math.log(0.75), math.log(1.33)))
    if kind < 0.30:
        return (a, b, c), 2.0, 2.0
    return (a, b, c), rng.uniform(2.0, 8.0), rng.uniform(2.0, 8.0)


def make_pairs(n, seed):
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(n):
        axes_i, n1i, n2i = random_shape(rng)
        axes_j, n1j, n2j = random_shape(rng)
        scale_j = rng.uniform(0.5, 2.0) / max(axes_j) * max(axes_i)
        axes_j = tuple(scale_j * np.asarray(axes_j))
        pi = Particle(axes_i, n1i, n2i, rng.uniform(-5, 5, 3), random_unit(rng, 4))
        qj = random_unit(rng, 4)
        pj0 = Particle(axes_j, n1j, n2j, np.zeros(3), qj)
        u = random_unit(rng, 3)
        depth = math.exp(rng.uniform(math.log(1e-3), math.log(0.1))) * min(pi.volume_radius, pj0.volume_radius)
        cj = pi.support(u) - pj0.support(-u) - depth * u
        rows.append([*axes_i, n1i, n2i, *pi.centre, *pi.quat, *axes_j, n1j, n2j, *cj, *qj])
    return np.array(rows)


# ------------------------------------------------------------------ test
def run_cli(rows):
    if not CLI.exists():
        pytest.fail(
            f"{CLI} is missing: build it with `cmake -S tests/cpp -B build/tests-cpp && cmake --build build/tests-cpp`"
        )
    text = "\n".join(",".join(f"{v:.17g}" for v in row) for row in rows) + "\n"
    proc = subprocess.run([str(CLI)], input=text, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    header = lines[0].split(",")
    table = [dict(zip(header, line.split(","), strict=True)) for line in lines[1:]]
    return table, proc.stderr


def test_kernels_match_independent_reference_on_random_pairs():
    rows = make_pairs(N_PAIRS, SEED)
    start = time.time()
    table, summary = run_cli(rows)
    cli_seconds = time.time() - start
    start = time.time()
    ref = compute_reference(rows)
    ref_seconds = time.time() - start
    assert len(table) == len(rows)

    status = np.array([r["status"] for r in table])
    kernel = np.array([[float(r[k]) for k in ("overlap", "nx", "ny", "nz", "scale")] for r in table])
    failed = status == "FAILED"
    nan_rows = ~np.isfinite(kernel).all(axis=1)
    ref_contact = ref[:, 0] > 0
    ok = (status == "CONTACT") & ref_contact
    rel = np.abs(kernel[ok, 0] - ref[ok, 0]) / ref[ok, 0]
    cosang = np.clip(np.sum(kernel[ok, 1:4] * ref[ok, 1:4], axis=1), -1, 1)
    sinang = np.linalg.norm(np.cross(kernel[ok, 1:4], ref[ok, 1:4]), axis=1)
    angle = np.arctan2(sinang, cosang)
    size = np.array(
        [
            min(
                Particle(r[0:3], r[3], r[4], r[5:8], r[8:12]).volume_radius,
                Particle(r[12:15], r[15], r[16], r[17:20], r[20:24]).volume_radius,
            )
            for r in rows
        ]
    )
    rel_depth = ref[:, 0] / size
    warm_diff = np.array([float(r["warm_overlap_diff"]) for r in table])

    print(f"\n{len(rows)} pairs; CLI {cli_seconds:.1f} s, reference {ref_seconds:.1f} s on 2 processes")
    print(
        f"reference overlaps: {rel_depth.min():.2e} .. {rel_depth.max():.2e} of the smaller volume-equivalent radius; "
        f"max reference stationarity residual {ref[:, 5].max():.1e}"
    )
    print(
        f"status: CONTACT {np.sum(status == 'CONTACT')}, NO_CONTACT {np.sum(status == 'NO_CONTACT')}, "
        f"FAILED {failed.sum()}, NaN rows {nan_rows.sum()}, reference says no contact {np.sum(~ref_contact)}"
    )
    print(
        f"relative overlap error: median {np.median(rel):.2e}, 99th pct {np.percentile(rel, 99):.2e}, "
        f"max {rel.max():.2e}"
    )
    print(f"normal angle error [rad]: median {np.median(angle):.2e}, max {angle.max():.2e}")
    print(f"warm vs cold overlap after a 0.01 rad / 1e-3 L move: max relative difference {warm_diff.max():.2e}")
    print(summary.strip())

    assert not nan_rows.any(), f"{nan_rows.sum()} kernel results contain NaN"
    assert failed.sum() == 0, f"{failed.sum()} kernel solves FAILED"
    assert ref_contact.all() and (status == "CONTACT").all(), "kernel and reference disagree on contact"
    assert np.median(rel) <= 1e-8, f"median relative overlap error {np.median(rel):.2e} > 1e-8"
    assert rel.max() <= 1e-5, f"max relative overlap error {rel.max():.2e} > 1e-5"
    assert angle.max() <= 1e-6, f"max normal angle error {angle.max():.2e} rad > 1e-6"
    assert warm_diff.max() <= 1e-9, f"warm and cold solves differ by {warm_diff.max():.2e}"
