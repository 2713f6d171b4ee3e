"""Superquadric midway kernels against an independent scipy reference on 10,000 random pairs.

The kernel (liggghts_src_patch/addon/superquadric_midway_kernels.h, via build/tests-cpp/sq_contact_cli)
solves Wang & Ji eqs. 2-3 by Newton. The reference here shares only the definitions:

* shape function  G = (F + 1)^(1/n1) - 1, F from Wang & Ji eq. 1 written out directly
  (n1 = LIGGGHTS blockiness[0] on z and outside, n2 = blockiness[1] on x, y);
* midway point    X0 = argmin_X max(G_i(X), G_j(X)), solved as "min t s.t. G_i <= t, G_j <= t" with
  SLSQP and polished with MINPACK Levenberg-Marquardt on  n_i + n_j = 0, G_i = G_j  (unit gradients,
  no multiplier, finite-difference Jacobian);
* normal n = grad G_i / |grad G_i| at X0; surface points X0 + alpha n, X0 - beta n by brentq;
  overlap alpha + beta.

Pairs: semi-axis ratio c/a in [0.25, 4] (log-uniform), b/a in [0.75, 1.33], 70 % general blockiness
n1, n2 in [2, 8], 25 % ellipsoids, 5 % spheres, sizes within a factor 2, uniform random orientations,
placed touching along a random direction and pushed together by 0.1-10 % of the smaller
volume-equivalent radius. Fixed seed.
"""
import math
import multiprocessing
import os
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq, least_squares, minimize

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "build" / "tests-cpp" / "sq_contact_cli"
N_PAIRS = 10_000
SEED = 20191234


# ------------------------------------------------------------------ shape function (eq. 1)
def rotation(q):
    """LIGGGHTS quat_to_mat (body -> world) of a normalised quaternion (w, x, y, z)."""
    w, i, j, k = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([
        [w * w + i * i - j * j - k * k, 2 * (i * j - k * w), 2 * (j * w + i * k)],
        [2 * (i * j + k * w), w * w - i * i + j * j - k * k, 2 * (j * k - i * w)],
        [2 * (i * k - j * w), 2 * (j * k + i * w), w * w - i * i - j * j + k * k],
    ])


class Particle:
    def __init__(self, axes, n1, n2, centre, quat):
        self.axes = np.asarray(axes, float)
        self.n1, self.n2 = float(n1), float(n2)
        self.centre = np.asarray(centre, float)
        self.quat = np.asarray(quat, float)
        self.R = rotation(quat)

    def G(self, X):
        """Normalised shape function and its world gradient."""
        x = self.R.T @ (np.asarray(X) - self.centre)
        s = x / self.axes
        a = np.abs(s)
        n1, n2 = self.n1, self.n2
        A = a[0] ** n2 + a[1] ** n2
        P = A ** (n1 / n2) + a[2] ** n1  # F + 1
        Apow = A ** (n1 / n2 - 1.0) if A > 0 else 0.0
        dP = np.array([
            n1 * Apow * a[0] ** (n2 - 1) * np.sign(s[0]),
            n1 * Apow * a[1] ** (n2 - 1) * np.sign(s[1]),
            n1 * a[2] ** (n1 - 1) * np.sign(s[2]),
        ]) / self.axes
        H = P ** (1.0 / n1)
        grad = (H / (n1 * P)) * dP
        return H - 1.0, self.R @ grad

    def support(self, u_world):
        """Surface point with outward normal u (construction only): gradient of the dual norm."""
        v = self.axes * (self.R.T @ u_world)
        q1, q2 = self.n1 / (self.n1 - 1), self.n2 / (self.n2 - 1)
        rho = (abs(v[0]) ** q2 + abs(v[1]) ** q2) ** (1 / q2)
        h = (rho ** q1 + abs(v[2]) ** q1) ** (1 / q1)
        drho = (rho / h) ** (q1 - 1)
        s = np.array([
            drho * np.sign(v[0]) * (abs(v[0]) / rho) ** (q2 - 1) if rho > 0 else 0.0,
            drho * np.sign(v[1]) * (abs(v[1]) / rho) ** (q2 - 1) if rho > 0 else 0.0,
            np.sign(v[2]) * (abs(v[2]) / h) ** (q1 - 1),
        ])
        return self.centre + self.R @ (self.axes * s)

    @property
    def volume_radius(self):
        g = math.gamma
        area = 4 * g(1 + 1 / self.n2) ** 2 / g(1 + 2 / self.n2)
        height = g(1 + 1 / self.n1) * g(1 + 2 / self.n1) / g(1 + 3 / self.n1)
        return (3 * 2 * np.prod(self.axes) * area * height / (4 * math.pi)) ** (1 / 3)


# ------------------------------------------------------------------ pairs
def random_unit(rng, dim):
    v = rng.normal(size=dim)
    return v / np.linalg.norm(v)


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
        scale_j = rng.uniform(0.5, 2.0) / max(axes_j)  * max(axes_i)
        axes_j = tuple(scale_j * np.asarray(axes_j))
        pi = Particle(axes_i, n1i, n2i, rng.uniform(-5, 5, 3), random_unit(rng, 4))
        qj = random_unit(rng, 4)
        pj0 = Particle(axes_j, n1j, n2j, np.zeros(3), qj)
        u = random_unit(rng, 3)
        depth = math.exp(rng.uniform(math.log(1e-3), math.log(0.1))) * min(pi.volume_radius, pj0.volume_radius)
        cj = pi.support(u) - pj0.support(-u) - depth * u
        rows.append([*axes_i, n1i, n2i, *pi.centre, *pi.quat, *axes_j, n1j, n2j, *cj, *qj])
    return np.array(rows)


def particles(row):
    return (Particle(row[0:3], row[3], row[4], row[5:8], row[8:12]),
            Particle(row[12:15], row[15], row[16], row[17:20], row[20:24]))


# ------------------------------------------------------------------ reference solve
def reference(row):
    pi, pj = particles(row)
    L = 0.5 * (pi.volume_radius + pj.volume_radius)
    origin = 0.5 * (pi.centre + pj.centre)

    def X_of(y):
        return origin + L * y[:3]

    def cons_fun(z):
        return np.array([z[3] - pi.G(X_of(z))[0], z[3] - pj.G(X_of(z))[0]])

    def cons_jac(z):
        gi, gj = pi.G(X_of(z))[1], pj.G(X_of(z))[1]
        return np.array([[*(-L * gi), 1.0], [*(-L * gj), 1.0]])

    # Start: midpoint of the construction's touching points (never from the kernel).
    u = (pj.centre - pi.centre) / np.linalg.norm(pj.centre - pi.centre)
    y0 = (0.5 * (pi.support(u) + pj.support(-u)) - origin) / L
    t0 = max(pi.G(X_of(y0))[0], pj.G(X_of(y0))[0])
    sol = minimize(lambda z: z[3], np.array([*y0, t0]), jac=lambda z: np.array([0, 0, 0, 1.0]), method="SLSQP",
                   constraints=[{"type": "ineq", "fun": cons_fun, "jac": cons_jac}],
                   options={"ftol": 1e-15, "maxiter": 500})

    def stationarity(y):
        fi, gi = pi.G(X_of(y))
        fj, gj = pj.G(X_of(y))
        return np.array([*(gi / np.linalg.norm(gi) + gj / np.linalg.norm(gj)), fi - fj])

    pol = least_squares(stationarity, sol.x[:3], method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    X0 = X_of(pol.x)
    fi, gi = pi.G(X0)
    n = gi / np.linalg.norm(gi)

    def exit_distance(p, direction):
        hi = L
        while p.G(X0 + hi * direction)[0] <= 0:
            hi *= 2
        return brentq(lambda s: p.G(X0 + s * direction)[0], 0.0, hi, xtol=1e-16 * L, rtol=8.9e-16, maxiter=200)

    overlap = exit_distance(pi, n) + exit_distance(pj, -n) if fi < 0 else 0.0
    return overlap, *n, fi + 1.0, float(np.max(np.abs(pol.fun)))


def compute_reference(rows):
    with multiprocessing.get_context("fork").Pool(min(2, os.cpu_count() or 1)) as pool:
        return np.array(pool.map(reference, rows, chunksize=64))


# ------------------------------------------------------------------ test
def run_cli(rows):
    if not CLI.exists():
        pytest.fail(f"{CLI} is missing: build it with `cmake -S tests/cpp -B build/tests-cpp && cmake --build build/tests-cpp`")
    text = "\n".join(",".join(f"{v:.17g}" for v in row) for row in rows) + "\n"
    proc = subprocess.run([str(CLI)], input=text, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    header = lines[0].split(",")
    table = [dict(zip(header, line.split(","))) for line in lines[1:]]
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
    size = np.array([min(Particle(r[0:3], r[3], r[4], r[5:8], r[8:12]).volume_radius,
                         Particle(r[12:15], r[15], r[16], r[17:20], r[20:24]).volume_radius) for r in rows])
    rel_depth = ref[:, 0] / size
    warm_diff = np.array([float(r["warm_overlap_diff"]) for r in table])

    print(f"\n{len(rows)} pairs; CLI {cli_seconds:.1f} s, reference {ref_seconds:.1f} s on 2 processes")
    print(f"reference overlaps: {rel_depth.min():.2e} .. {rel_depth.max():.2e} of the smaller volume-equivalent radius; "
          f"max reference stationarity residual {ref[:, 5].max():.1e}")
    print(f"status: CONTACT {np.sum(status == 'CONTACT')}, NO_CONTACT {np.sum(status == 'NO_CONTACT')}, "
          f"FAILED {failed.sum()}, NaN rows {nan_rows.sum()}, reference says no contact {np.sum(~ref_contact)}")
    print(f"relative overlap error: median {np.median(rel):.2e}, 99th pct {np.percentile(rel, 99):.2e}, max {rel.max():.2e}")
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
