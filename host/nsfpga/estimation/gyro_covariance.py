# SPDX-License-Identifier: Apache-2.0
"""The covariance of a gyro's window means, from its noise description (ARW, bias
instability, rate random walk), for the generalised least-squares heading.

A window k spans [a_k, b_k] seconds of instrument time (length T_k = b_k - a_k) and the
record carries the mean m_k = (1/T_k) int_{a_k}^{b_k} e(t) dt of the rate error e(t) in
volts. Each noise term is a zero-mean process with covariance function R(s, t); the
covariance of two window means is the double integral

    C_kl = 1 / (T_k T_l)  int_{a_k}^{b_k} int_{a_l}^{b_l} R(s, t) dt ds,

and the terms are independent, so their C add. In closed form (N, B, K in volts: the
scale factor times the deg/h figures, N per sqrt(s), K per sqrt(s)):

* white rate noise (ARW N): R = N^2 delta(s - t), so C_kl = N^2 |[a_k, b_k] n [a_l, b_l]| /
  (T_k T_l): N^2 / T_k on the diagonal, 0 between windows that do not overlap;
* rate random walk (K): Brownian motion from the first window's start t0, R = K^2 min(s, t)
  (s, t from t0). With min(s, t) = (s + t - |s - t|) / 2 and H_3(u) = |u|^3 / 6 (H_3'' =
  |u|),

      C_kl = K^2 [ (c_k + c_l) / 2 - D_3 / (2 T_k T_l) ],
      D_3 = H_3(b_k - a_l) - H_3(a_k - a_l) - H_3(b_k - b_l) + H_3(a_k - b_l),

  c the window centres: K^2 (a_k + T_k / 3) on the diagonal and K^2 c_k for window k
  before window l. The walk's value at t0 is a constant common to every window, which the
  fit's bias term absorbs, so the covariance needs no origin but the first window;
* bias instability (flicker, B): as in the simulated gyro (docs/scenarios.md, "The
  models"), a sum of first-order Gauss-Markov (Ornstein-Uhlenbeck) processes with time
  constants tau_j = T_min r^j up to T_max (r = sqrt(10), two a decade), each of variance
  q = B^2 ln(r) / pi, which puts the Allan floor at 0.664 B inside the band. One process
  has R = q exp(-|s - t| / tau); with H_tau(u) = tau^2 phi(|u| / tau), phi(x) = e^(-x) + x
  - 1 (H_tau'' = exp(-|u| / tau)),

      C_kl = q / (T_k T_l) [ H(b_k - a_l) - H(a_k - a_l) - H(b_k - b_l) + H(a_k - b_l) ],

  which is 2 q tau^2 phi(T / tau) / T^2 on the diagonal and q tau^2 e^(-g / tau) (1 -
  e^(-T_k / tau)) (1 - e^(-T_l / tau)) / (T_k T_l) between windows a gap g apart.

The Allan variance of a term at tau = T is (C_11 + C_22 - 2 C_12) / 2 for two windows of T
back to back: N^2 / T, K^2 T / 3 and, inside the flicker band, (2 ln 2 / pi) B^2
(tests/host/test_gyro_covariance.py checks each, and each C against a Monte Carlo of the
processes).

Drift and warm-up are trends, not noise: the fit's drift terms take them (models.py).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from nsfpga.errors import InputError

FLICKER_RATIO = math.sqrt(10.0)  # two Gauss-Markov processes a decade, as the plant
FLICKER_TMIN_WINDOWS = 0.1  # the band's shortest time constant, in windows (the plant's)
FLICKER_TMAX_S = 1.0e7  # and its longest (the plant's)

# The keys of a gyro description in deg/h (a scenario's [gyro], nsfpga allan --json) and in
# volts (nsfpga allan --json of a recording without a scale factor).
DEG_KEYS = ("arw_deg_rt_h", "bias_instability_deg_h", "rrw_deg_h_rt_h")
VOLT_KEYS = ("arw_v_rt_s", "bias_instability_v", "rrw_v_per_rt_s")


@dataclass(frozen=True)
class GyroNoise:
    """A gyro's noise in the units of the records (volts, seconds).

    arw_v_rt_s: white rate noise N (V sqrt(s)); bias_instability_v: B (V; Allan floor
    0.664 B); rrw_v_per_rt_s: rate random walk K (V / sqrt(s)). The flicker band runs from
    ``flicker_tmin_s`` (None: a tenth of the window) to ``flicker_tmax_s``. ``source`` says
    where the description came from. ``trend_degree``: the lowest degree of the fit's drift
    polynomial that the gyro's trends need (1 for a drift, 2 for a warm-up: its curvature;
    0 for none); not noise, so not in the covariance.
    """

    arw_v_rt_s: float = 0.0
    bias_instability_v: float = 0.0
    rrw_v_per_rt_s: float = 0.0
    flicker_tmin_s: float | None = None
    flicker_tmax_s: float = FLICKER_TMAX_S
    flicker_ratio: float = FLICKER_RATIO
    source: str = ""
    trend_degree: int = 0  # the drift degree the gyro's trends need: 1 drift, 2 warm-up

    def __post_init__(self) -> None:
        for name in ("arw_v_rt_s", "bias_instability_v", "rrw_v_per_rt_s", "flicker_tmax_s",
                     "flicker_ratio"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise InputError(f"gyro description: {name} must be a finite number >= 0, "
                                 f"got {value!r}")
        if self.flicker_tmin_s is not None and not self.flicker_tmin_s > 0:
            raise InputError(f"gyro description: flicker_tmin_s must be > 0, "
                             f"got {self.flicker_tmin_s!r}")
        if not self.flicker_ratio > 1.0:
            raise InputError(f"gyro description: flicker_ratio must be > 1, "
                             f"got {self.flicker_ratio!r}")
        if not (isinstance(self.trend_degree, int) and self.trend_degree >= 0):
            raise InputError(f"gyro description: trend_degree must be a whole number >= 0, "
                             f"got {self.trend_degree!r}")
        if self.arw_v_rt_s == self.bias_instability_v == self.rrw_v_per_rt_s == 0.0:
            where = f" ({self.source})" if self.source else ""
            raise InputError(f"gyro description{where} has no noise: ARW, bias instability "
                             "and rate random walk are all 0 or unknown")

    @property
    def white_only(self) -> bool:
        return self.bias_instability_v == 0.0 and self.rrw_v_per_rt_s == 0.0

    def flicker_taus(self, window_s: float) -> np.ndarray:
        """The Gauss-Markov time constants of the flicker band (the plant's loop)."""
        t_min = self.flicker_tmin_s if self.flicker_tmin_s is not None \
            else FLICKER_TMIN_WINDOWS * window_s
        taus = []
        tau = t_min
        while tau <= self.flicker_tmax_s * self.flicker_ratio ** 0.01:
            taus.append(tau)
            tau *= self.flicker_ratio
        return np.array(taus)

    @property
    def flicker_process_variance(self) -> float:
        """q = B^2 ln(r) / pi: each process's variance (V^2)."""
        return self.bias_instability_v ** 2 * math.log(self.flicker_ratio) / math.pi

    def as_dict(self) -> dict[str, Any]:
        return {"source": self.source, "arw_v_rt_s": self.arw_v_rt_s,
                "bias_instability_v": self.bias_instability_v,
                "rrw_v_per_rt_s": self.rrw_v_per_rt_s, "trend_degree": self.trend_degree}


# ------------------------------------------------------------------------ the integrals

def _phi(x: np.ndarray) -> np.ndarray:
    """e^(-x) + x - 1 for x >= 0, accurate for small x (the series below 0.01)."""
    x = np.asarray(x, dtype=np.float64)

    def series(xs: np.ndarray) -> np.ndarray:
        return xs * xs * (0.5 - xs * (1.0 / 6.0 - xs * (1.0 / 24.0 - xs * (
            1.0 / 120.0 - xs * (1.0 / 720.0 - xs / 5040.0)))))

    top = float(x.max()) if x.size else 0.0
    if top < 1e-2:  # a slow process: the series everywhere
        return series(x)
    out = x + np.expm1(-x)
    small = x < 1e-2
    if np.any(small):
        out[small] = series(x[small])
    return out


def _rectangle(h: Any, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """int_{a_k}^{b_k} int_{a_l}^{b_l} f(s - t) dt ds for all k, l, where h'' = f, h even."""
    ak, bk = a[:, None], b[:, None]
    al, bl = a[None, :], b[None, :]
    return h(bk - al) - h(ak - al) - h(bk - bl) + h(ak - bl)


def _check_windows(start_s: Any, end_s: Any) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(start_s, dtype=np.float64).ravel()
    b = np.asarray(end_s, dtype=np.float64).ravel()
    if a.shape != b.shape:
        raise InputError(f"{a.size} window starts but {b.size} ends")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise InputError("window times must be finite")
    if not np.all(b > a):
        raise InputError("every window must end after it starts")
    return a, b


def white_covariance(start_s: Any, end_s: Any, arw: float) -> np.ndarray:
    """White rate noise N (per sqrt(s)): N^2 |overlap| / (T_k T_l)."""
    a, b = _check_windows(start_s, end_s)
    overlap = np.clip(np.minimum(b[:, None], b[None, :]) - np.maximum(a[:, None], a[None, :]),
                      0.0, None)
    t = b - a
    return arw * arw * overlap / np.outer(t, t)


def random_walk_covariance(start_s: Any, end_s: Any, rrw: float) -> np.ndarray:
    """Rate random walk K (per sqrt(s)), the walk started at the first window's start."""
    a, b = _check_windows(start_s, end_s)
    t0 = float(a.min())
    a, b = a - t0, b - t0
    t = b - a
    c = 0.5 * (a + b)
    d3 = _rectangle(lambda u: np.abs(u) ** 3 / 6.0, a, b)
    return rrw * rrw * (0.5 * (c[:, None] + c[None, :]) - d3 / (2.0 * np.outer(t, t)))


def gauss_markov_covariance(start_s: Any, end_s: Any, variance: float,
                            tau_s: float) -> np.ndarray:
    """One first-order Gauss-Markov process of ``variance`` and time constant ``tau_s``."""
    a, b = _check_windows(start_s, end_s)
    t0 = float(a.min())
    a, b = a - t0, b - t0
    t = b - a
    rect = _rectangle(lambda u: tau_s * tau_s * _phi(np.abs(u) / tau_s), a, b)
    return variance * rect / np.outer(t, t)


def flicker_covariance(start_s: Any, end_s: Any, noise: GyroNoise) -> np.ndarray:
    """Bias instability B as the plant makes it: the sum of the band's Gauss-Markov
    processes, each of variance q = B^2 ln(r) / pi."""
    a, b = _check_windows(start_s, end_s)
    out = np.zeros((a.size, a.size))
    if noise.bias_instability_v == 0.0:
        return out
    q = noise.flicker_process_variance
    for tau in noise.flicker_taus(float(np.median(b - a))):
        out += gauss_markov_covariance(a, b, q, float(tau))
    return out


def window_covariance(start_s: Any, end_s: Any, noise: GyroNoise) -> np.ndarray:
    """The covariance (V^2) of the window means over [start_s, end_s] of every term."""
    a, b = _check_windows(start_s, end_s)
    cov = np.zeros((a.size, a.size))
    if noise.arw_v_rt_s:
        cov += white_covariance(a, b, noise.arw_v_rt_s)
    if noise.rrw_v_per_rt_s:
        cov += random_walk_covariance(a, b, noise.rrw_v_per_rt_s)
    if noise.bias_instability_v:
        cov += flicker_covariance(a, b, noise)
    return 0.5 * (cov + cov.T)


def allan_variance(noise: GyroNoise, tau_s: float) -> float:
    """The Allan variance at tau of the description, from two back-to-back windows'
    covariance: (C_11 + C_22 - 2 C_12) / 2."""
    c = window_covariance([0.0, tau_s], [tau_s, 2.0 * tau_s], noise)
    return 0.5 * float(c[0, 0] + c[1, 1] - 2.0 * c[0, 1])


# ------------------------------------------------------------------------ descriptions

def from_scenario(scenario: Any) -> GyroNoise:
    """The gyro of a :class:`~nsfpga.sim.scenario.Scenario` in volts: the white noise of
    its window mean (noise_mv, which a --sim-noise-mv override replaces) times
    sqrt(window_s), B and K times the scale factor (K per sqrt(h) / 60 = per sqrt(s)); a
    warm-up asks for a drift of degree 2, a drift for degree 1."""
    g = scenario.gyro
    arw = scenario.noise_mv * 1e-3 * math.sqrt(scenario.turntable.window_s)
    trend = 2 if g.warmup_deg_h else 1 if g.drift_deg_h_per_h else 0
    return GyroNoise(arw_v_rt_s=arw,
                     bias_instability_v=g.scale_v_per_deg_h * g.bias_instability_deg_h,
                     rrw_v_per_rt_s=g.scale_v_per_deg_h * g.rrw_deg_h_rt_h / 60.0,
                     flicker_tmin_s=FLICKER_TMIN_WINDOWS * scenario.turntable.window_s,
                     source=f"scenario {scenario.name}", trend_degree=trend)


def _value(doc: Mapping[str, Any], key: str, where: str) -> float:
    """A description's term: a number >= 0, or null (the record does not show it: 0)."""
    value = doc[key]
    if value is None:
        return 0.0
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value) or value < 0:
        raise InputError(f"{where}: {key} must be a number >= 0 or null, got {value!r}")
    return float(value)


def from_description(doc: Mapping[str, Any], where: str = "gyro description") -> GyroNoise:
    """A gyro description as ``nsfpga allan --json`` writes it (or by hand): in deg/h,
    ``scale_v_per_deg_h`` and ``arw_deg_rt_h``, ``bias_instability_deg_h``,
    ``rrw_deg_h_rt_h``; or, for a rate in volts (``rate_unit`` "V"), ``arw_v_rt_s``,
    ``bias_instability_v``, ``rrw_v_per_rt_s``. A null term (not shown by the record)
    counts as 0; a missing key is an InputError naming it. A drift the record shows
    (``drift_deg_h_per_h`` or ``drift_v_per_s`` not null or 0) asks for a drift of degree 1,
    a ``warmup_deg_h`` (optional key) other than 0 for degree 2."""
    if not isinstance(doc, Mapping):
        raise InputError(f"{where}: must be a JSON object of the gyro's noise terms")
    volts = doc.get("rate_unit") == "V" or (
        all(k in doc for k in VOLT_KEYS) and not all(k in doc for k in DEG_KEYS))
    if volts:
        missing = [k for k in VOLT_KEYS if k not in doc]
        if missing:
            raise InputError(f"{where}: missing key(s) {', '.join(missing)} (a rate in "
                             f"volts needs {', '.join(VOLT_KEYS)})")
        n, b, k = (_value(doc, key, where) for key in VOLT_KEYS)
        return GyroNoise(n, b, k, source=where, trend_degree=_trend(doc, "drift_v_per_s"))
    missing = [k for k in ("scale_v_per_deg_h", *DEG_KEYS) if k not in doc]
    if missing:
        raise InputError(f"{where}: missing key(s) {', '.join(missing)} (a gyro description "
                         f"needs scale_v_per_deg_h and {', '.join(DEG_KEYS)}, as nsfpga "
                         "allan --json writes them)")
    scale = doc["scale_v_per_deg_h"]
    if isinstance(scale, bool) or not isinstance(scale, int | float) \
            or not math.isfinite(scale) or scale <= 0:
        raise InputError(f"{where}: scale_v_per_deg_h must be a number > 0, got {scale!r}")
    n, b, k = (_value(doc, key, where) for key in DEG_KEYS)
    return GyroNoise(arw_v_rt_s=scale * n * 60.0, bias_instability_v=scale * b,
                     rrw_v_per_rt_s=scale * k / 60.0, source=where,
                     trend_degree=_trend(doc, "drift_deg_h_per_h"))


def _trend(doc: Mapping[str, Any], drift_key: str) -> int:
    """The drift degree a description's trends need: 2 with a warm-up, 1 with a drift."""
    def given(key: str) -> bool:
        v = doc.get(key)
        return isinstance(v, int | float) and not isinstance(v, bool) and v != 0

    return 2 if given("warmup_deg_h") else 1 if given(drift_key) else 0


def load_gyro_noise(spec: Any) -> GyroNoise:
    """A gyro description from a :class:`GyroNoise`, a Scenario, a mapping, the path of
    a JSON file (``nsfpga allan --json``) or a scenario's name or TOML file."""
    if isinstance(spec, GyroNoise):
        return spec
    from nsfpga.sim.scenario import Scenario, load_scenario

    if isinstance(spec, Scenario):
        return from_scenario(spec)
    if isinstance(spec, Mapping):
        return from_description(spec)
    if not isinstance(spec, str | os.PathLike):
        raise InputError(f"a gyro description must be a scenario (name or .toml), a JSON "
                         f"file or a mapping, got {spec!r}")
    text = os.fspath(spec)
    if text.endswith(".json"):
        path = Path(text)
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(f"{path}: no such file") from None
        except OSError as exc:
            raise InputError(f"{path}: cannot read: {exc.strerror or exc}") from None
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"{path}: not a JSON file: {exc}") from None
        return from_description(doc, str(path))
    return from_scenario(load_scenario(spec))
