"""Independent high-accuracy reference for superquadric pair contact geometry (numpy + scipy).

Shared by tests/python/test_kernels_reference.py and the benchmarks in tests/bench/. It shares only the
definitions with the C++ kernels (liggghts_src_patch/addon/kernels/superquadric_midway_kernels.h):

* shape function  G = (F + 1)^(1/n1) - 1, F from Wang & Ji eq. 1 written out directly
  (n1 = LIGGGHTS blockiness[0] on z and outside, n2 = blockiness[1] on x, y);
* midway point    X0 = argmin_X max(G_i(X), G_j(X)), solved as "min t s.t. G_i <= t, G_j <= t" with
  SLSQP and polished with MINPACK Levenberg-Marquardt on  n_i + n_j = 0, G_i = G_j  (unit gradients,
  no multiplier, finite-difference Jacobian);
* normal n = grad G_i / |grad G_i| at X0; surface points X0 + alpha n, X0 - beta n by brentq;
  overlap alpha + beta, contact point halfway between the surface points.

A pair is one row of 24 numbers: a_i, b_i, c_i, n1_i, n2_i, x_i, y_i, z_i, qw_i, qx_i, qy_i, qz_i, then
the same 12 for j (the input format of tests/cpp/sq_contact_cli and tests/bench/contact_bench).
"""

import math
import multiprocessing
import os

import numpy as np
from scipy.optimize import brentq, least_squares, minimize

# Columns of reference(row), in order.
REFERENCE_COLUMNS = ("overlap", "nx", "ny", "nz", "scale", "residual", "cpx", "cpy", "cpz")


# ------------------------------------------------------------------ shape function (eq. 1)
def rotation(q):
    """LIGGGHTS quat_to_mat (body -> world) of a normalised quaternion (w, x, y, z)."""
    w, i, j, k = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [w * w + i * i - j * j - k * k, 2 * (i * j - k * w), 2 * (j * w + i * k)],
            [2 * (i * j + k * w), w * w - i * i + j * j - k * k, 2 * (j * k - i * w)],
            [2 * (i * k - j * w), 2 * (j * k + i * w), w * w - i * i - j * j + k * k],
        ]
    )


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
        dP = (
            np.array(
                [
                    n1 * Apow * a[0] ** (n2 - 1) * np.sign(s[0]),
                    n1 * Apow * a[1] ** (n2 - 1) * np.sign(s[1]),
                    n1 * a[2] ** (n1 - 1) * np.sign(s[2]),
                ]
            )
            / self.axes
        )
        H = P ** (1.0 / n1)
        grad = (H / (n1 * P)) * dP
        return H - 1.0, self.R @ grad

    def support(self, u_world):
        """Surface point with outward normal u (construction only): gradient of the dual norm."""
        v = self.axes * (self.R.T @ u_world)
        q1, q2 = self.n1 / (self.n1 - 1), self.n2 / (self.n2 - 1)
        rho = (abs(v[0]) ** q2 + abs(v[1]) ** q2) ** (1 / q2)
        h = (rho**q1 + abs(v[2]) ** q1) ** (1 / q1)
        drho = (rho / h) ** (q1 - 1)
        s = np.array(
            [
                drho * np.sign(v[0]) * (abs(v[0]) / rho) ** (q2 - 1) if rho > 0 else 0.0,
                drho * np.sign(v[1]) * (abs(v[1]) / rho) ** (q2 - 1) if rho > 0 else 0.0,
                np.sign(v[2]) * (abs(v[2]) / h) ** (q1 - 1),
            ]
        )
        return self.centre + self.R @ (self.axes * s)

    @property
    def volume_radius(self):
        g = math.gamma
        area = 4 * g(1 + 1 / self.n2) ** 2 / g(1 + 2 / self.n2)
        height = g(1 + 1 / self.n1) * g(1 + 2 / self.n1) / g(1 + 3 / self.n1)
        return (3 * 2 * np.prod(self.axes) * area * height / (4 * math.pi)) ** (1 / 3)


def random_unit(rng, dim):
    v = rng.normal(size=dim)
    return v / np.linalg.norm(v)


def particles(row):
    return (
        Particle(row[0:3], row[3], row[4], row[5:8], row[8:12]),
        Particle(row[12:15], row[15], row[16], row[17:20], row[20:24]),
    )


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
    sol = minimize(
        lambda z: z[3],
        np.array([*y0, t0]),
        jac=lambda z: np.array([0, 0, 0, 1.0]),
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": cons_fun, "jac": cons_jac}],
        options={"ftol": 1e-15, "maxiter": 500},
    )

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

    if fi < 0:
        alpha, beta = exit_distance(pi, n), exit_distance(pj, -n)
    else:
        alpha = beta = 0.0
    contact_point = X0 + 0.5 * (alpha - beta) * n
    return (alpha + beta, *n, fi + 1.0, float(np.max(np.abs(pol.fun))), *contact_point)


def compute_reference(rows, processes=2):
    """reference() of every row (columns REFERENCE_COLUMNS), on up to `processes` forked processes."""
    with multiprocessing.get_context("fork").Pool(min(processes, os.cpu_count() or 1)) as pool:
        return np.array(pool.map(reference, rows, chunksize=64))
