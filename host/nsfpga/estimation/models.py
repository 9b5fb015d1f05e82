# SPDX-License-Identifier: Apache-2.0
"""The least-squares models of the heading: ``ls``, ``drift``, ``harmonic``, ``gls``, ``auto``.

Every model is linear in its coefficients. Position k (the k-th record, in the order the
records arrive) has the encoder angle theta_k and the window [a_k, b_k] of instrument
time; its window mean is

    y_k = R + a cos(theta_k) + b sin(theta_k)                      ls: (bias, cos, sin)
          + sum_{d=1..D} c_d <u^d>_k                               drift: + t1 .. tD
          + sum_{j=2..K} (a_j cos(j theta_k) + b_j sin(j theta_k))  harmonic: + cos2, sin2 ..
          + e_k,

psi = atan2(b, a), A = hypot(a, b). <u^d>_k is the mean over the window of u^d, u the
instrument time mapped onto [-1, 1] over the seek (u = 2 (t - t_first) / (t_last - t_first)
- 1), so the drift columns are exact for a polynomial trend and well conditioned.

``ls``, ``drift`` and ``harmonic`` are ordinary least squares, e ~ N(0, s^2 I): the
coefficients' covariance is s^2 (X^T X)^-1 with s^2 = RSS / (n - p), and the heading's
sigma is the delta method on (a, b), sigma_psi^2 = (b^2 V_aa - 2 a b V_ab + a^2 V_bb) / A^4.
``ls`` is :func:`nsfpga.estimation.ls.fit_ls` itself, whose sigma is the paper's eq. 12,
sqrt(2 / n) s / A (the same for evenly spread positions).

``gls`` is generalised least squares, e ~ N(0, C) with C the covariance of the window means
that a gyro description gives (gyro_covariance.py: white, flicker, rate random walk, at the
windows' exact times), plus the drift columns of degree D (D may be 0): beta =
(X^T C^-1 X)^-1 X^T C^-1 y, and the heading's sigma is the delta method on (X^T C^-1
X)^-1, C alone (no residual scaling). chi2 / (n - p) = r^T C^-1 r / (n - p) tells how
well C describes the residuals (1 when it does).

The models are compared by the likelihood of the data's n - 1 contrasts (the window means
less their mean: every model has the bias, which the contrasts remove exactly, so they do
not depend on the description's constant part, the value of the slow flicker or the walk
at the first window):

    OLS:  ln L = -(n - 1) / 2 [ln(2 pi RSS / (n - 1)) + 1],               k = p (s^2 counts)
    GLS:  ln L = -1/2 [(n - 1) ln 2 pi + ln det C + ln(1^T C^-1 1) - ln n + r^T C^-1 r],
          k = p - 1,

AIC = 2 k - 2 ln L, BIC = k ln(n - 1) - 2 ln L. ``auto`` fits every candidate and keeps
the one with the lowest criterion: without a gyro description ls, drift of degree 1..2 and
harmonic with K = 2..K (white noise of unknown size); with one, gls with a drift of degree
0..2 and gls with the harmonics 2..K (the description's noise). ``drift`` and ``gls``
without a degree: ``drift`` by the criterion (1..2), ``gls`` from the description (0; 1 with
a drift; 2 with a warm-up, whose curvature is the part the residuals cannot show), which
inside ``auto`` is the lowest degree tried.

Two limits of a choice by the residuals, measured in tests/host/test_models.py:

* The noise model is not chosen by the criterion. Flicker looks white at the scale of the
  residuals once a drift polynomial has taken its slow part, so the likelihood hardly tells
  the two apart (on flicker-dominated seeks a criterion preferred OLS with a drift a quarter
  of the time), yet its slow part turns the heading, which only the covariance knows: with a
  gyro description the candidates are gls ones, without one they are OLS ones.
* A term the visiting order confounds with the curve does not show in the residuals: in a
  sequential visit t is theta / omega, so odd powers of t resemble sin(theta) and even ones
  cos(theta), and a drift term left out turns the heading while the fit absorbs it. A
  criterion keeps the degrees the residuals need, not those the heading needs; when the
  gyro's warm-up is known, give the degree (``drift_degree``). Each degree costs accuracy
  in a sequential visit (90 positions, white noise: 17" for ls, about 25", 30-70", 70-200"
  for degrees 1, 2, 3), much less in an order that visits the angles out of turn. So a
  criterion's drift (degree d >= 1 beyond what the description explains) is fitted with
  degree d + 1, and an automatic degree is at most 2 (AUTO_MAX_DEGREE); a higher one is
  for --drift-degree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from nsfpga.errors import InputError
from nsfpga.estimation.gyro_covariance import GyroNoise, window_covariance
from nsfpga.estimation.ls import ARCSEC_PER_RAD, Fit, _heading_deg, fit_ls

MODELS = ("ls", "drift", "harmonic", "gls", "auto")
CRITERIA = ("bic", "aic")
DEFAULT_MODEL = "ls"
DEFAULT_HARMONICS = 3
DEFAULT_CRITERION = "bic"
MAX_DRIFT_DEGREE = 8
MAX_HARMONICS = 32
AUTO_MAX_DEGREE = 2  # the highest drift degree an automatic choice tries (module docstring)
_RANK_RTOL = 1e-10


@dataclass(frozen=True)
class WindowTimes:
    """Each record's window [start_s, end_s] in instrument time, and where they came from."""

    start_s: np.ndarray
    end_s: np.ndarray
    source: str

    def __post_init__(self) -> None:
        a = np.asarray(self.start_s, dtype=np.float64)
        b = np.asarray(self.end_s, dtype=np.float64)
        if a.ndim != 1 or a.shape != b.shape:
            raise InputError("window times: one start and one end per record")
        if not (np.isfinite(a).all() and np.isfinite(b).all() and np.all(b > a)):
            raise InputError("window times: every window must end after it starts")

    def __len__(self) -> int:
        return int(np.asarray(self.start_s).size)

    @property
    def mid_s(self) -> np.ndarray:
        return 0.5 * (np.asarray(self.start_s) + np.asarray(self.end_s))


def plan_times(n: int, index_s: float, settle_s: float, window_s: float,
               source: str = "") -> WindowTimes:
    """The window times of n positions visited one after another, each a move (index_s),
    the settling (settle_s) and the window (window_s): record k's window starts at
    k (index_s + settle_s + window_s) + index_s + settle_s.

    This is the plan's time, not a measured one: the records carry no instrument time
    (the simulated instrument's compressed clock is not it), and a real instrument adds
    the wait for the next ADC sample to each position (the simulated one 6 to 40 ms,
    docs/scenarios.md "Instrument time"), which a polynomial drift does not notice."""
    for name, v in (("index_s", index_s), ("settle_s", settle_s)):
        if not (math.isfinite(v) and v >= 0):
            raise InputError(f"window times: {name} must be >= 0, got {v!r}")
    if not (math.isfinite(window_s) and window_s > 0):
        raise InputError(f"window times: window_s must be > 0, got {window_s!r}")
    period = index_s + settle_s + window_s
    start = np.arange(n) * period + index_s + settle_s
    text = source or (f"plan: {index_s:g} s index + {settle_s:g} s settle + {window_s:g} s "
                      "window per position, in the records' order")
    return WindowTimes(start, start + window_s, text)


# ------------------------------------------------------------------------ design

@dataclass(frozen=True)
class Terms:
    """The columns of a model: bias, cos, sin, drift of ``drift_degree``, harmonics to
    ``harmonics`` (1: none)."""

    drift_degree: int = 0
    harmonics: int = 1

    def names(self) -> list[str]:
        out = ["bias", "cos", "sin"]
        out += [f"t{d}" for d in range(1, self.drift_degree + 1)]
        for k in range(2, self.harmonics + 1):
            out += [f"cos{k}", f"sin{k}"]
        return out

    @property
    def count(self) -> int:
        return 3 + self.drift_degree + 2 * max(0, self.harmonics - 1)


def time_columns(times: WindowTimes, degree: int) -> np.ndarray:
    """The window means of u^d, d = 1..degree, u the time on [-1, 1] over the seek."""
    a = np.asarray(times.start_s, dtype=np.float64)
    b = np.asarray(times.end_s, dtype=np.float64)
    lo, hi = float(a.min()), float(b.max())
    ua = 2.0 * (a - lo) / (hi - lo) - 1.0
    ub = 2.0 * (b - lo) / (hi - lo) - 1.0
    cols = [(ub ** (d + 1) - ua ** (d + 1)) / ((d + 1) * (ub - ua)) for d in range(1, degree + 1)]
    return np.column_stack(cols) if cols else np.zeros((a.size, 0))


def design(theta: np.ndarray, terms: Terms, times: WindowTimes | None) -> np.ndarray:
    """The design matrix of ``terms`` (columns in the order of ``terms.names()``)."""
    n = theta.size
    cols = [np.ones(n), np.cos(theta), np.sin(theta)]
    if terms.drift_degree:
        if times is None:
            raise InputError("a drift model needs each record's instrument time")
        cols += list(time_columns(times, terms.drift_degree).T)
    for k in range(2, terms.harmonics + 1):
        cols += [np.cos(k * theta), np.sin(k * theta)]
    return np.column_stack(cols)


# ------------------------------------------------------------------------ the fit

@dataclass(frozen=True)
class ModelFit(Fit):
    """A :class:`~nsfpga.estimation.ls.Fit` of one model, with its terms, coefficients and
    the figures that compare it with the others (``details``: the report's model keys)."""

    model: str = "ls"
    model_terms: tuple[str, ...] = ("bias", "cos", "sin")
    coefficients: dict[str, float] = field(default_factory=dict, repr=False, compare=False)
    details: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def as_dict(self) -> dict[str, Any]:
        out = super().as_dict()
        out["model"] = self.model
        out["model_terms"] = list(self.model_terms)
        out.update(self.details)
        return out


def _check_inputs(theta_rad: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
    try:
        theta = np.asarray(theta_rad, dtype=np.float64)
        yy = np.asarray(y, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"angles and values must be numbers: {exc}") from None
    if theta.ndim != 1 or theta.shape != yy.shape:
        raise InputError("angles and values must be one-dimensional and pair up one to one")
    if not (np.isfinite(theta).all() and np.isfinite(yy).all()):
        raise InputError("angles and values must be finite")
    return theta, yy


def _need(name: str, terms: Terms, n: int) -> None:
    p = terms.count
    if n < p + 1:
        raise InputError(f"model {name} has {p} terms ({', '.join(terms.names())}); {n} "
                         f"positions are too few (at least {p + 1})")


def _rank_check(name: str, x: np.ndarray) -> None:
    sv = np.linalg.svd(x, compute_uv=False)
    rank = int(np.sum(sv > sv[0] * _RANK_RTOL))
    if rank < x.shape[1]:
        raise InputError(f"model {name}: the positions cannot separate its {x.shape[1]} "
                         f"terms (the design matrix has rank {rank}); use fewer terms or "
                         "more positions")


def _heading_sigma_arcsec(a: float, b: float, cov_ab: np.ndarray) -> float:
    amp2 = a * a + b * b
    if amp2 == 0.0:
        return math.inf
    var = (b * b * cov_ab[0, 0] - 2.0 * a * b * cov_ab[0, 1] + a * a * cov_ab[1, 1]) / (
        amp2 * amp2)
    return math.sqrt(max(var, 0.0)) * ARCSEC_PER_RAD


def _criteria(loglik: float, k: int, n: int) -> dict[str, float]:
    return {"loglik": loglik, "parameters": k, "aic": 2.0 * k - 2.0 * loglik,
            "bic": k * math.log(n - 1) - 2.0 * loglik}


def _make_fit(model: str, terms: Terms, coef: np.ndarray, y0: float, cov: np.ndarray,
              residuals: np.ndarray, residual_std: float, sigma: float,
              details: dict[str, Any]) -> ModelFit:
    n = residuals.size
    a, b = float(coef[1]), float(coef[2])
    names = terms.names()
    values = [float(v) for v in coef]
    values[0] += y0
    return ModelFit(
        method="ls", heading_deg=_heading_deg(b, a), sigma_arcsec=sigma,
        amplitude_v=math.hypot(a, b), bias_v=values[0], a=a, b=b, positions=n,
        residuals=residuals, residual_std_v=residual_std,
        residual_sum_v=float(np.sum(residuals)), model=model, model_terms=tuple(names),
        coefficients=dict(zip(names, values, strict=True)),
        details={"coefficients": dict(zip(names, values, strict=True)),
                 "coefficient_sigmas": dict(zip(names, np.sqrt(np.clip(np.diag(cov), 0, None))
                                               .tolist(), strict=True)),
                 **details})


def fit_ols(theta: np.ndarray, y: np.ndarray, terms: Terms, times: WindowTimes | None,
            model: str) -> ModelFit:
    """Ordinary least squares of ``terms``; sigma from s^2 (X^T X)^-1."""
    n = theta.size
    _need(model, terms, n)
    x = design(theta, terms, times)
    _rank_check(model, x)
    y0 = float(np.mean(y))
    coef, _, _, _ = np.linalg.lstsq(x, y - y0, rcond=None)
    residuals = (y - y0) - x @ coef
    rss = float(residuals @ residuals)
    p = x.shape[1]
    s2 = rss / (n - p)
    cov = s2 * np.linalg.inv(x.T @ x)
    sigma = _heading_sigma_arcsec(float(coef[1]), float(coef[2]), cov[1:3, 1:3])
    loglik = -0.5 * (n - 1) * (math.log(2.0 * math.pi * max(rss, 1e-300) / (n - 1)) + 1.0)
    return _make_fit(model, terms, coef, y0, cov, residuals, math.sqrt(s2), sigma,
                     _criteria(loglik, p, n))


def fit_gls(theta: np.ndarray, y: np.ndarray, terms: Terms, times: WindowTimes,
            cov_y: np.ndarray, model: str = "gls") -> ModelFit:
    """Generalised least squares with the window means' covariance ``cov_y``; sigma from
    (X^T C^-1 X)^-1 alone."""
    n = theta.size
    _need(model, terms, n)
    x = design(theta, terms, times)
    _rank_check(model, x)
    scale = float(np.mean(np.diag(cov_y)))
    try:
        chol = np.linalg.cholesky(cov_y / scale)
    except np.linalg.LinAlgError:
        raise InputError("the gyro description's covariance of these windows is not "
                         "positive definite") from None
    y0 = float(np.mean(y))
    # whiten X, y and the bias column at once: L^-1 [X, y, 1] / sqrt(scale)
    w = np.linalg.solve(chol, np.column_stack((x, y - y0, np.ones(n)))) / math.sqrt(scale)
    xw, yw, ones_w = w[:, :-2], w[:, -2], w[:, -1]
    coef, _, _, _ = np.linalg.lstsq(xw, yw, rcond=None)
    cov = np.linalg.inv(xw.T @ xw)
    residuals = (y - y0) - x @ coef
    chi2 = float(np.sum((yw - xw @ coef) ** 2))
    logdet = 2.0 * float(np.sum(np.log(np.diag(chol)))) + n * math.log(scale)
    p = x.shape[1]
    loglik = -0.5 * ((n - 1) * math.log(2.0 * math.pi) + logdet
                     + math.log(float(ones_w @ ones_w)) - math.log(n) + chi2)
    sigma = _heading_sigma_arcsec(float(coef[1]), float(coef[2]), cov[1:3, 1:3])
    residual_std = math.sqrt(float(residuals @ residuals) / (n - p))
    return _make_fit(model, terms, coef, y0, cov, residuals, residual_std, sigma,
                     {**_criteria(loglik, p - 1, n), "gls_chi2_dof": chi2 / (n - p)})


def fit_plain_ls(theta: np.ndarray, y: np.ndarray) -> ModelFit:
    """``ls``: :func:`fit_ls` exactly (heading, eq. 12 sigma), with the model's keys."""
    base = fit_ls(theta, y)
    n = theta.size
    x = design(theta, Terms(), None)
    y0 = float(np.mean(y))
    rss = float(base.residuals @ base.residuals)
    loglik = -0.5 * (n - 1) * (math.log(2.0 * math.pi * max(rss, 1e-300) / (n - 1)) + 1.0)
    coef = np.array([base.bias_v - y0, base.a, base.b])
    cov = base.residual_std_v ** 2 * np.linalg.inv(x.T @ x)
    fit = _make_fit("ls", Terms(), coef, y0, cov, base.residuals, base.residual_std_v,
                    base.sigma_arcsec, _criteria(loglik, 3, n))
    # the very numbers of fit_ls (bias, heading, amplitude as it computed them)
    return ModelFit(**{**{f: getattr(base, f) for f in base.__dataclass_fields__},
                       "model": "ls", "model_terms": fit.model_terms,
                       "coefficients": fit.coefficients, "details": fit.details})


def min_positions(model: str, drift_degree: int | None = None,
                  harmonics: int = DEFAULT_HARMONICS) -> int:
    """The fewest positions ``model`` can fit (its smallest set of terms plus one)."""
    if model == "drift":
        return Terms(drift_degree=drift_degree or 1).count + 1
    if model == "harmonic":
        return Terms(harmonics=harmonics).count + 1
    if model == "gls":
        return Terms(drift_degree=drift_degree or 0).count + 1
    return 4


# ------------------------------------------------------------------------ the choice

@dataclass(frozen=True)
class Candidate:
    model: str
    terms: Terms


def _fit_candidate(c: Candidate, theta: np.ndarray, y: np.ndarray, times: WindowTimes | None,
                   cov_y: np.ndarray | None) -> ModelFit:
    if c.model == "ls":
        return fit_plain_ls(theta, y)
    if c.model == "gls":
        assert times is not None and cov_y is not None
        return fit_gls(theta, y, c.terms, times, cov_y)
    return fit_ols(theta, y, c.terms, times, c.model)


def _label(c: Candidate) -> str:
    if c.model == "drift":
        return f"drift (degree {c.terms.drift_degree})"
    if c.model == "harmonic":
        return f"harmonic (K = {c.terms.harmonics})"
    if c.model == "gls":
        if c.terms.harmonics > 1:
            return f"gls (harmonics K = {c.terms.harmonics})"
        return f"gls (drift degree {c.terms.drift_degree})"
    return c.model


def choose(candidates: list[Candidate], theta: np.ndarray, y: np.ndarray,
           times: WindowTimes | None, cov_y: np.ndarray | None, criterion: str,
           requested: str) -> ModelFit:
    """Fit every candidate, keep the one with the lowest criterion; the result's
    ``details['model_choice']`` lists each candidate's figures and says why."""
    rows: list[dict[str, Any]] = []
    best: tuple[float, ModelFit, Candidate] | None = None
    for c in candidates:
        row: dict[str, Any] = {"model": c.model, "label": _label(c),
                               "terms": c.terms.names()}
        try:
            fit = _fit_candidate(c, theta, y, times, cov_y)
        except InputError as exc:
            row["skipped"] = str(exc)
            rows.append(row)
            continue
        row.update({k: fit.details[k] for k in ("loglik", "parameters", "aic", "bic")})
        row.update(heading_deg=fit.heading_deg, sigma_arcsec=fit.sigma_arcsec)
        rows.append(row)
        score = fit.details[criterion]
        if best is None or score < best[0]:
            best = (score, fit, c)
    if best is None:
        why = "; ".join(f"{r['label']}: {r['skipped']}" for r in rows)
        raise InputError(f"model {requested}: no candidate fits these records ({why})")
    score, fit, chosen = best
    fitted = sorted((r for r in rows if "skipped" not in r), key=lambda r: r[criterion])
    why = f"{_label(chosen)} has the lowest {criterion.upper()} ({score:.2f})"
    if len(fitted) > 1:
        nxt = fitted[1]
        why += (f", {nxt[criterion] - score:.2f} below the next, {nxt['label']} "
                f"({nxt[criterion]:.2f})")
    choice = {"requested": requested, "criterion": criterion, "chosen": chosen.model,
              "chosen_label": _label(chosen), "why": why, "candidates": rows}
    return ModelFit(**{**{f: getattr(fit, f) for f in fit.__dataclass_fields__},
                       "details": {**fit.details, "model_choice": choice}})


def fit_model(theta_rad: Any, y: Any, model: str = DEFAULT_MODEL, *,
              drift_degree: int | None = None, harmonics: int = DEFAULT_HARMONICS,
              criterion: str = DEFAULT_CRITERION, times: WindowTimes | None = None,
              noise: GyroNoise | None = None) -> ModelFit:
    """Fit ``model`` (one of :data:`MODELS`) to the window means ``y`` at ``theta_rad``.

    drift_degree: the drift polynomial's degree for ``drift`` (>= 1) and ``gls`` (>= 0);
    None chooses it by ``criterion``. harmonics: the highest multiple K of theta of
    ``harmonic`` (>= 2; ``auto`` tries 2..K). ``times``: the windows' instrument times
    (``drift``, ``gls``, ``auto``); ``noise``: the gyro description (``gls``; ``auto``
    tries gls only with one). InputError for too few positions or terms the positions
    cannot separate.
    """
    if model not in MODELS:
        raise InputError(f"unknown model {model!r}; choose one of {', '.join(MODELS)}")
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose one of "
                         f"{', '.join(CRITERIA)}")
    theta, yy = _check_inputs(theta_rad, y)
    n = theta.size
    if times is not None and len(times) != n:
        raise InputError(f"{len(times)} window times for {n} records")
    if model == "ls":
        return fit_plain_ls(theta, yy)
    if model == "harmonic":
        if harmonics < 2:
            raise InputError(f"model harmonic needs harmonics >= 2, got {harmonics}")
        return _with_details(fit_ols(theta, yy, Terms(harmonics=harmonics), None, "harmonic"),
                             harmonics=harmonics)
    if model in ("drift", "gls", "auto") and times is None:
        raise InputError(f"model {model} needs each record's instrument time")
    assert times is not None
    cov_y = None
    if model in ("gls", "auto") and noise is not None:
        cov_y = _covariance(times, noise)
    if model == "gls" and cov_y is None:
        raise InputError("model gls needs a gyro description (ARW, bias instability, rate "
                         "random walk)")
    extra: dict[str, Any] = {"time_axis": times.source}
    if cov_y is not None and noise is not None:
        extra["gyro_model"] = noise.as_dict()
    if model == "drift":
        if drift_degree is not None:
            if drift_degree < 1:
                raise InputError(f"model drift needs a drift degree >= 1, got {drift_degree}")
            fit = fit_ols(theta, yy, Terms(drift_degree=drift_degree), times, "drift")
        else:
            fit = _auto_degree("drift", range(1, AUTO_MAX_DEGREE + 1), theta, yy, times,
                               None, criterion)
        return _with_details(fit, drift_degree=_degree(fit), **extra)
    if model == "gls":
        assert cov_y is not None
        assert noise is not None
        if drift_degree is not None:
            fit = fit_gls(theta, yy, Terms(drift_degree=drift_degree), times, cov_y)
            return _with_details(fit, drift_degree=drift_degree, **extra)
        degree = noise.trend_degree
        fit = fit_gls(theta, yy, Terms(drift_degree=degree), times, cov_y)
        why = {0: "the gyro description has no drift or warm-up: degree 0",
               1: "the gyro description has a drift: degree 1"}.get(
            degree, f"the gyro description has a warm-up: degree {degree}")
        return _with_details(fit, drift_degree=degree, **extra,
                             drift_degree_choice={"why": why, "from": "gyro description"})
    # auto
    degrees = range(1, AUTO_MAX_DEGREE + 1) if drift_degree is None \
        else range(max(1, drift_degree), max(1, drift_degree) + 1)
    ks = range(2, max(2, harmonics) + 1)
    if cov_y is None:
        cands = [Candidate("ls", Terms())]
        cands += [Candidate("drift", Terms(drift_degree=d)) for d in degrees]
        cands += [Candidate("harmonic", Terms(harmonics=k)) for k in ks]
        note = "no gyro description: OLS candidates (white noise of unknown size)"
    else:
        assert noise is not None
        floor = min(noise.trend_degree, AUTO_MAX_DEGREE) if drift_degree is None \
            else drift_degree
        gdeg = range(floor, AUTO_MAX_DEGREE + 1) if drift_degree is None \
            else range(drift_degree, drift_degree + 1)
        cands = [Candidate("gls", Terms(drift_degree=d)) for d in gdeg]
        cands += [Candidate("gls", Terms(drift_degree=floor, harmonics=k)) for k in ks]
        note = ("gls candidates: the gyro description gives the noise, the criterion the "
                "terms")
    fit = choose(cands, theta, yy, times, cov_y, criterion, "auto")
    choice = {**fit.details["model_choice"], "note": note}
    if drift_degree is None:
        fit = _guarded(fit, theta, yy, times, cov_y,
                       0 if noise is None else min(noise.trend_degree, AUTO_MAX_DEGREE))
        if "drift_degree_guard" in fit.details:
            choice["why"] += "; " + fit.details["drift_degree_guard"]
            choice["chosen_label"] = _label(Candidate(fit.model, Terms(
                drift_degree=_degree(fit), harmonics=_harmonics(fit))))
    fit = _with_details(fit, model_choice=choice)
    more: dict[str, Any] = {"time_axis": times.source}
    if fit.model in ("drift", "gls"):
        more["drift_degree"] = _degree(fit)
    if _harmonics(fit) > 1:
        more["harmonics"] = _harmonics(fit)
    if fit.model == "gls" and noise is not None:
        more["gyro_model"] = noise.as_dict()
    return _with_details(fit, **more)


_COV_CACHE: dict[tuple[bytes, bytes, GyroNoise], np.ndarray] = {}


def _covariance(times: WindowTimes, noise: GyroNoise) -> np.ndarray:
    """window_covariance of these windows, the last one kept (a Monte Carlo of seeks with
    one plan computes it once)."""
    key = (np.asarray(times.start_s, dtype=np.float64).tobytes(),
           np.asarray(times.end_s, dtype=np.float64).tobytes(), noise)
    if key not in _COV_CACHE:
        _COV_CACHE.clear()
        _COV_CACHE[key] = window_covariance(times.start_s, times.end_s, noise)
    return _COV_CACHE[key]


def _degree(fit: ModelFit) -> int:
    return sum(1 for t in fit.model_terms if t.startswith("t"))


def _harmonics(fit: ModelFit) -> int:
    return 1 + sum(1 for t in fit.model_terms if t.startswith("cos") and t != "cos")


def _with_details(fit: ModelFit, **more: Any) -> ModelFit:
    return ModelFit(**{**{f: getattr(fit, f) for f in fit.__dataclass_fields__},
                       "details": {**fit.details, **more}})


def _auto_degree(model: str, degrees: range, theta: np.ndarray, y: np.ndarray,
                 times: WindowTimes, cov_y: np.ndarray | None, criterion: str,
                 floor: int = 0) -> ModelFit:
    """The degree of the drift polynomial with the lowest criterion (guarded above
    ``floor``, the degree the gyro description's trends need)."""
    cands = [Candidate(model, Terms(drift_degree=d)) for d in degrees]
    chosen = choose(cands, theta, y, times, cov_y, criterion, model)
    choice = chosen.details["model_choice"]
    fit = _guarded(chosen, theta, y, times, cov_y, floor)
    why = choice["why"]
    if "drift_degree_guard" in fit.details:
        why += "; " + fit.details["drift_degree_guard"]
    details = {k: v for k, v in fit.details.items() if k != "model_choice"}
    details["drift_degree_choice"] = {
        "criterion": criterion, "why": why,
        "candidates": [{k: r[k] for k in ("label", criterion, "skipped") if k in r}
                       for r in choice["candidates"]]}
    return ModelFit(**{**{f: getattr(fit, f) for f in fit.__dataclass_fields__},
                       "details": details})


def _guarded(fit: ModelFit, theta: np.ndarray, y: np.ndarray, times: WindowTimes,
             cov_y: np.ndarray | None, floor: int = 0) -> ModelFit:
    """A drift the criterion found beyond ``floor`` (degree d > floor, chosen, not given)
    is fitted with degree d + 1 (at most AUTO_MAX_DEGREE): the next term is the one the
    visiting order may confound with the curve, which the residuals cannot show (module
    docstring). ``floor`` is the degree the gyro description's own trends need (0 without
    one): a degree the description explains is not a finding."""
    d = _degree(fit)
    if not floor < d < AUTO_MAX_DEGREE:
        return fit
    terms = Terms(drift_degree=d + 1, harmonics=_harmonics(fit))
    try:
        if fit.model == "gls":
            assert cov_y is not None
            more = fit_gls(theta, y, terms, times, cov_y)
        else:
            more = fit_ols(theta, y, terms, times, fit.model)
    except InputError:
        return fit
    note = (f"the criterion found a drift of degree {d}; fitted with degree {d + 1}, the "
            "next term being one the residuals cannot show")
    return ModelFit(**{**{f: getattr(more, f) for f in more.__dataclass_fields__},
                       "details": {**more.details, "drift_degree_guard": note}})
