# SPDX-License-Identifier: Apache-2.0
"""The Allan deviation of a gyro's rate and the fit of its noise terms.

The overlapping Allan deviation sigma(tau) of a rate series (one value per window of tau0
seconds, back to back) comes from allantools (``oadev``); the fit is ours. The Allan
variance of the IEEE Std 952 gyro model is a sum of independent terms (tau in seconds,
rates in deg/h or volts):

    sigma^2(tau) = a / tau                   angle random walk N:   a = N^2      (N per sqrt(s))
                 + b                         bias instability B:    b = (2 ln 2 / pi) B^2
                 + c tau                     rate random walk K:    c = K^2 / 3  (K per sqrt(s))
                 + d tau^2                   rate ramp (drift) D:   d = D^2 / 2  (D per s)

so sigma = N / sqrt(tau) on the -1/2 slope, the flicker floor 0.664 B, K sqrt(tau / 3) on
the +1/2 slope and D tau / sqrt(2) on the +1 slope. The coefficients (a, b, c, d) >= 0 are
fitted by weighted non-negative least squares to the measured sigma^2: each point weighted
by its relative uncertainty sqrt(2 / edf), edf from allantools' ``edf_simple`` for the noise
type that dominates that tau in a first fit (white FM where none is fitted yet). The
uncertainties are the fit's, times SCATTER_FACTOR: the fit takes the points as independent,
which overlapping estimates at neighbouring taus are not. bench/allan_fit.py measures the
scatter over 30 synthetic records (white + flicker + random walk, 2^16 s each): without the
factor it was 1.9 to 2.1 times the fit's uncertainty, with it 0.95 to 1.04.

A term is reported only where the record shows it: it must carry at least half of the
model's variance at some measured tau and be fitted at more than twice the fit's own
uncertainty (before SCATTER_FACTOR); otherwise its value is None and ``why`` says what
hides it, with the largest value the data allow (the fitted value plus twice the reported
uncertainty). Units: N in deg/sqrt(h), B in
deg/h, K in deg/h/sqrt(h), D in deg/h/h when the rate is in deg/h; in volts: V sqrt(s),
V, V/sqrt(s), V/s.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from nsfpga.errors import InputError

FLICKER_FLOOR = math.sqrt(2.0 * math.log(2.0) / math.pi)  # 0.664: floor / B
TERMS = ("arw", "bias_instability", "rrw", "drift")
ALPHA = {"arw": 0, "bias_instability": -1, "rrw": -2, "drift": -2}  # frequency-PSD exponent
SHOW_SHARE = 0.5  # a term must carry this share of sigma^2 at some tau to be reported
SHOW_SIGMAS = 2.0  # ... and be fitted at more than this many uncertainties
MIN_POINTS = 32  # rates needed for a deviation
TAUS_PER_DECADE = 8
MAX_TAU_FRACTION = 0.2  # the longest tau: this fraction of the record (edf ~ 5 and up)
SCATTER_FACTOR = 2.0  # the fit's uncertainties times this: the scatter between records

# Conversions of the fitted coefficients to the reported units, for a rate in deg/h.
_DEG_UNITS = {"arw": ("deg/sqrt(h)", 1.0 / 60.0), "bias_instability": ("deg/h", 1.0),
              "rrw": ("deg/h/sqrt(h)", 60.0), "drift": ("deg/h/h", 3600.0)}
_VOLT_UNITS = {"arw": "V sqrt(s)", "bias_instability": "V", "rrw": "V/sqrt(s)",
               "drift": "V/s"}


@dataclass(frozen=True)
class AllanCurve:
    """The overlapping Allan deviation at taus_s (allantools oadev)."""

    taus_s: np.ndarray
    adev: np.ndarray
    pairs: np.ndarray  # allantools' n: overlapping pairs at each tau
    tau0_s: float
    points: int  # rates in the series

    @property
    def m(self) -> np.ndarray:
        """Averaging factors tau / tau0."""
        return np.rint(self.taus_s / self.tau0_s).astype(int)


@dataclass(frozen=True)
class Term:
    """One fitted noise term."""

    name: str
    value: float | None  # in ``unit``; None when the record does not show it
    uncertainty: float | None
    unit: str
    why: str | None = None  # why it is None
    upper_bound: float | None = None  # with value None: the largest value the data allow


@dataclass
class AllanFit:
    """The deviation, the fitted terms and the model curve."""

    curve: AllanCurve
    unit: str  # "deg/h" or "V"
    terms: dict[str, Term]
    coefficients: dict[str, float]  # a, b, c, d of sigma^2 (tau in s, the rate's unit)
    model_adev: np.ndarray = field(repr=False)
    edf: np.ndarray = field(repr=False)

    def value(self, name: str) -> float | None:
        return self.terms[name].value


def log_taus(tau0_s: float, points: int, per_decade: int = TAUS_PER_DECADE) -> np.ndarray:
    """Averaging times from tau0 to MAX_TAU_FRACTION of the record, log-spaced, whole
    multiples of tau0, each once."""
    m_max = max(1, int(points * MAX_TAU_FRACTION))
    ms = np.unique(np.rint(np.logspace(0, math.log10(m_max),
                                       max(2, int(per_decade * math.log10(m_max)) + 1))))
    return ms.astype(float) * tau0_s


def allan_curve(rate: Any, tau0_s: float, taus_s: Any | None = None) -> AllanCurve:
    """The overlapping Allan deviation of a rate series sampled every tau0_s seconds."""
    import allantools

    y = np.asarray(rate, dtype=np.float64).ravel()
    if y.size < MIN_POINTS:
        raise InputError(f"{y.size} rates: an Allan deviation needs at least {MIN_POINTS}")
    if not np.isfinite(y).all():
        raise InputError("the rate series holds non-finite values")
    if not (math.isfinite(tau0_s) and tau0_s > 0):
        raise InputError(f"the sample interval must be > 0 s, got {tau0_s}")
    taus = log_taus(tau0_s, y.size) if taus_s is None else np.asarray(taus_s, dtype=float)
    t, dev, _err, n = allantools.oadev(y, rate=1.0 / tau0_s, data_type="freq", taus=taus)
    keep = np.asarray(n) > 0
    return AllanCurve(np.asarray(t)[keep], np.asarray(dev)[keep], np.asarray(n)[keep],
                      float(tau0_s), int(y.size))


def _design(taus: np.ndarray) -> np.ndarray:
    return np.stack([1.0 / taus, np.ones_like(taus), taus, taus**2], axis=1)


def _nnls_weighted(a: np.ndarray, s: np.ndarray, rel: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """min sum ((A p - s) / (s rel))^2 over p >= 0 (every subset of free terms tried: four
    terms); returns p and its covariance (free terms only, zeros elsewhere)."""
    w = 1.0 / (s * rel)
    aw, sw = a * w[:, None], s * w
    best: tuple[float, np.ndarray, np.ndarray] | None = None
    for k in range(1, a.shape[1] + 1):
        for free in itertools.combinations(range(a.shape[1]), k):
            cols = list(free)
            sub = aw[:, cols]
            p_sub, *_ = np.linalg.lstsq(sub, sw, rcond=None)
            if (p_sub < 0).any():
                continue
            cost = float(np.sum((sub @ p_sub - sw) ** 2))
            if best is None or cost < best[0] - 1e-12 * abs(cost):
                p = np.zeros(a.shape[1])
                p[cols] = p_sub
                cov = np.zeros((a.shape[1], a.shape[1]))
                dof = max(1, sub.shape[0] - len(cols))
                scale = max(1.0, cost / dof)  # a poor fit widens the uncertainties
                cov[np.ix_(cols, cols)] = _inverse_normal(sub) * scale
                best = (cost, p, cov)
    assert best is not None
    return best[1], best[2]


def _nnls_weighted_all(a: np.ndarray, s: np.ndarray, rel: np.ndarray) -> np.ndarray:
    """The covariance of the unconstrained weighted fit with every term free."""
    w = 1.0 / (s * rel)
    aw, sw = a * w[:, None], s * w
    p, *_ = np.linalg.lstsq(aw, sw, rcond=None)
    cost = float(np.sum((aw @ p - sw) ** 2))
    scale = max(1.0, cost / max(1, aw.shape[0] - aw.shape[1]))
    return _inverse_normal(aw) * scale


def _inverse_normal(a: np.ndarray) -> np.ndarray:
    """(A^T A)^-1 with A's columns scaled to unit norm first: 1/tau .. tau^2 span twenty
    decades, and an unscaled pseudo-inverse would drop the small directions (a variance
    of zero)."""
    norms = np.linalg.norm(a, axis=0)
    norms[norms == 0] = 1.0
    an = a / norms[None, :]
    return np.linalg.pinv(an.T @ an) / np.outer(norms, norms)


def _edf(curve: AllanCurve, alphas: np.ndarray) -> np.ndarray:
    import allantools

    n_phase = curve.points + 1
    return np.array([max(1.0, float(allantools.edf_simple(n_phase, int(m), int(al))))
                     for m, al in zip(curve.m, alphas, strict=True)])


def fit_terms(curve: AllanCurve, unit: str = "deg/h") -> AllanFit:
    """Fit N, B, K, D to the curve (see the module); unit is the rate's: "deg/h" or "V"."""
    if unit not in ("deg/h", "V"):
        raise ValueError(f"unit must be deg/h or V, got {unit!r}")
    taus = curve.taus_s
    s = curve.adev**2
    if taus.size < 3 or not (s > 0).all():
        raise InputError("too few averaging times with a deviation to fit (a longer "
                         "record, or a non-constant rate, is needed)")
    a = _design(taus)
    alphas = np.zeros(taus.size, dtype=int)
    for _ in range(2):  # edf for white FM first, then for the term that dominates each tau
        edf = _edf(curve, alphas)
        p, cov = _nnls_weighted(a, s, np.sqrt(2.0 / edf))
        parts = a * p[None, :]
        dominant = np.argmax(parts, axis=1)
        alphas = np.array([ALPHA[TERMS[i]] for i in dominant])
    model = a @ p
    share = parts / model[:, None]
    coef = dict(zip("abcd", p.tolist(), strict=True))
    # a term the fit left out (p = 0) gets the uncertainty it has in the fit of all four
    free_cov = _nnls_weighted_all(a, s, np.sqrt(2.0 / edf))
    for i in range(len(TERMS)):
        if cov[i, i] == 0.0:
            cov[i, i] = free_cov[i, i]
    terms = {name: _term(name, i, p, cov, share, taus, unit, curve)
             for i, name in enumerate(TERMS)}
    return AllanFit(curve, unit, terms, coef, np.sqrt(model), edf)


def _convert(name: str, coef: float, sigma: float, unit: str) -> tuple[float, float, str]:
    """(value, uncertainty, unit) of a term from its sigma^2 coefficient."""
    if name == "arw":
        v = math.sqrt(coef)
        u = sigma / (2 * v) if v > 0 else math.sqrt(sigma)
    elif name == "bias_instability":
        v = math.sqrt(coef) / FLICKER_FLOOR
        u = (sigma / (2 * math.sqrt(coef)) if coef > 0 else math.sqrt(sigma)) / FLICKER_FLOOR
    elif name == "rrw":
        v = math.sqrt(3.0 * coef)
        u = 3.0 * sigma / (2 * v) if v > 0 else math.sqrt(3.0 * sigma)
    else:
        v = math.sqrt(2.0 * coef)
        u = 2.0 * sigma / (2 * v) if v > 0 else math.sqrt(2.0 * sigma)
    if unit == "deg/h":
        label, k = _DEG_UNITS[name]
        return v * k, u * k, label
    return v, u, _VOLT_UNITS[name]


def _term(name: str, i: int, p: np.ndarray, cov: np.ndarray, share: np.ndarray,
          taus: np.ndarray, unit: str, curve: AllanCurve) -> Term:
    sigma = math.sqrt(max(cov[i, i], 0.0))  # the fit's own; reported times SCATTER_FACTOR
    value, unc, label = _convert(name, float(p[i]), SCATTER_FACTOR * sigma, unit)
    strong = float(share[:, i].max()) >= SHOW_SHARE
    significant = p[i] > SHOW_SIGMAS * sigma
    if strong and significant:
        return Term(name, value, unc, label)
    record_s = curve.points * curve.tau0_s
    top = _convert(name, float(p[i]) + SHOW_SIGMAS * SCATTER_FACTOR * sigma, 0.0, unit)[0]
    if strong:
        why = (f"it dominates some taus but the fit does not separate it from zero "
               f"({value:.3g} +- {unc:.3g} {label}): a longer record is needed")
        return Term(name, None, None, label, why=why, upper_bound=top)
    others = [TERMS[j] for j in range(len(TERMS)) if j != i]
    hider = max(others, key=lambda n: float(share[:, TERMS.index(n)].max()))
    if name in ("rrw", "drift"):
        why = (f"the record ({record_s:.0f} s, taus up to {taus[-1]:.0f} s) is too short: "
               f"{hider} dominates every tau")
    elif name == "arw":
        why = f"the shortest tau ({taus[0]:g} s) is too long: {hider} dominates every tau"
    else:
        why = (f"no flicker floor: {hider} dominates every tau from {taus[0]:g} to "
               f"{taus[-1]:.0f} s")
    return Term(name, None, None, label, why=why, upper_bound=top)


def report(fit: AllanFit) -> dict[str, Any]:
    """The JSON keys of a fit: the terms in the scenario file's names (a gyro description
    later commands accept), their uncertainties and reasons, and the curve."""
    out: dict[str, Any] = {"rate_unit": fit.unit}
    keys = {"arw": "arw_deg_rt_h", "bias_instability": "bias_instability_deg_h",
            "rrw": "rrw_deg_h_rt_h", "drift": "drift_deg_h_per_h"} if fit.unit == "deg/h" else {
        "arw": "arw_v_rt_s", "bias_instability": "bias_instability_v", "rrw": "rrw_v_per_rt_s",
        "drift": "drift_v_per_s"}
    for name, key in keys.items():
        t = fit.terms[name]
        out[key] = t.value
        out[f"{key}_uncertainty"] = t.uncertainty
        if t.value is None:
            out[f"{key}_why"] = t.why
            out[f"{key}_upper_bound"] = t.upper_bound
    if fit.unit != "deg/h":  # the gyro description's keys say why they are empty
        for key in ("arw_deg_rt_h", "bias_instability_deg_h", "rrw_deg_h_rt_h",
                    "drift_deg_h_per_h"):
            out[key] = None
            out[f"{key}_why"] = "no scale factor: the rate is in volts"
    c = fit.curve
    out.update(tau0_s=c.tau0_s, rates=c.points, record_s=c.points * c.tau0_s,
               taus_s=c.taus_s.tolist(), adev=c.adev.tolist(), adev_model=fit.model_adev.tolist(),
               edf=fit.edf.tolist())
    return out
