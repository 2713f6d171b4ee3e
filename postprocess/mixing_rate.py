"""Mixing rate from the Lacey index curve (Wang & Ji 2019, eq. 11).

    I(t) = I0 + (If - I0) erf(R_m t),   t measured from the start of rotation t0

Fitted by least squares (scipy.optimize.curve_fit); I0 and If are free
unless fixed.  The 95 % confidence interval of R_m is
R_m ± t_{0.975, dof} · sqrt(cov[R_m, R_m]) with dof = points - free
parameters (covariance scaled by the residual variance, curve_fit's default).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit
from scipy.special import erf, erfinv, stdtrit


def erf_mixing_curve(t, i0, i_final, rate):
    return i0 + (i_final - i0) * erf(rate * t)


@dataclass(frozen=True)
class MixingRate:
    rate: float                   # R_m, 1/s
    ci95: tuple[float, float]
    i0: float
    i_final: float
    dof: int
    residual_std: float


class MixingRateFit:
    """Fit eq. 11 to (time, lacey); ``run()`` sets ``results`` (a :class:`MixingRate`).

    Points before ``t0`` (rotation not started) are left out; ``fix_i0`` /
    ``fix_if`` hold I0 / If at the given value instead of fitting them.
    """

    def __init__(self, time, lacey, t0: float = 0.0, fix_i0: float | None = None,
                 fix_if: float | None = None):
        time, lacey = np.asarray(time, float), np.asarray(lacey, float)
        if time.shape != lacey.shape or time.ndim != 1:
            raise ValueError("time and lacey must be 1-D sequences of equal length")
        if not (np.isfinite(time).all() and np.isfinite(lacey).all()):
            raise ValueError("time and Lacey values must be finite (found NaN or inf)")
        after_start = time >= t0
        self.time = time[after_start] - t0
        self.lacey = lacey[after_start]
        self.fixed = {"i0": fix_i0, "i_final": fix_if}
        self.free_names = [name for name in ("i0", "i_final") if self.fixed[name] is None] + ["rate"]
        if self.time.size <= len(self.free_names):
            raise ValueError(
                f"{self.time.size} point(s) at t >= t0 = {t0}; fitting {len(self.free_names)} "
                f"parameter(s) with a confidence interval needs at least {len(self.free_names) + 1}"
            )
        self.results: MixingRate | None = None

    def _initial_guess(self) -> dict:
        start = self.fixed["i0"] if self.fixed["i0"] is not None else self.lacey[0]
        end = self.fixed["i_final"] if self.fixed["i_final"] is not None else self.lacey[-1]
        # Time at which the curve is half-way; erf(x) = 1/2 at x = erfinv(1/2).
        halfway = np.abs(self.lacey - 0.5 * (start + end)).argmin()
        t_half = self.time[halfway] if self.time[halfway] > 0 else np.ptp(self.time) / 2
        return {"i0": start, "i_final": end, "rate": erfinv(0.5) / max(t_half, np.finfo(float).tiny)}

    def _model(self, t, *free_values):
        values = {**self.fixed, **dict(zip(self.free_names, free_values))}
        return erf_mixing_curve(t, values["i0"], values["i_final"], values["rate"])

    def run(self) -> "MixingRateFit":
        guess = self._initial_guess()
        lower = [-np.inf] * (len(self.free_names) - 1) + [0.0]
        try:
            values, covariance = curve_fit(
                self._model, self.time, self.lacey, p0=[guess[name] for name in self.free_names],
                bounds=(lower, np.inf),
            )
        except (RuntimeError, ValueError) as err:
            raise ValueError(f"mixing-rate fit failed: {err}") from None
        rate, rate_variance = values[-1], covariance[-1, -1]
        if not (np.isfinite(rate_variance) and rate_variance >= 0):
            raise ValueError("mixing-rate fit failed: R_m is not constrained by the data (flat curve?)")
        fitted = {**self.fixed, **dict(zip(self.free_names, values))}
        if np.isclose(fitted["i_final"], fitted["i0"], rtol=0.0, atol=1e-9):
            raise ValueError("mixing-rate fit failed: the fitted curve is flat (If = I0), R_m is undefined")
        dof = self.time.size - len(self.free_names)
        half_width = stdtrit(dof, 0.975) * np.sqrt(rate_variance)  # Student-t quantile
        residuals = self.lacey - self._model(self.time, *values)
        self.results = MixingRate(
            rate=float(rate), ci95=(float(rate - half_width), float(rate + half_width)),
            i0=float(fitted["i0"]), i_final=float(fitted["i_final"]), dof=dof,
            residual_std=float(np.sqrt(np.sum(residuals**2) / dof)),
        )
        return self
