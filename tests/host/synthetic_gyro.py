# SPDX-License-Identifier: Apache-2.0
"""Synthetic seeks for the estimator tests, generated from the mathematics of the noise
processes (not from the estimators' covariance code): white rate noise, rate random walk
and flicker as a sum of Gauss-Markov processes, each stepped exactly between sample times,
sampled at points inside each window and averaged, the way the simulated gyro does.

All rates in volts, times in seconds; every function draws many records at once (axis 0).
"""

from __future__ import annotations

import math

import numpy as np

EARTH_AMPLITUDE_V = 3.23
PAPER_WHITE_V = 2.1e-3  # white noise of a 0.5 s window mean


def uniform(n: int) -> np.ndarray:
    return 2.0 * np.pi * np.arange(n) / n


def plan_windows(n: int, index_s: float = 0.2, settle_s: float = 2.5,
                 window_s: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    period = index_s + settle_s + window_s
    start = np.arange(n) * period + index_s + settle_s
    return start, start + window_s


def sample_times(start: np.ndarray, end: np.ndarray, per_window: int) -> np.ndarray:
    """(n, per_window) sample instants: the midpoints of equal sub-intervals of each window."""
    frac = (np.arange(per_window) + 0.5) / per_window
    return start[:, None] + (end - start)[:, None] * frac[None, :]


def flicker_taus(t_min: float, t_max: float = 1e7, ratio: float = math.sqrt(10.0)) -> list[float]:
    taus = []
    tau = t_min
    while tau <= t_max * ratio ** 0.01:
        taus.append(tau)
        tau *= ratio
    return taus


def window_means(rng: np.random.Generator, records: int, start: np.ndarray, end: np.ndarray, *,
                 arw: float = 0.0, rrw: float = 0.0, flicker_b: float = 0.0,
                 flicker_tmin: float = 0.05, flicker_tmax: float = 1e7,
                 per_window: int = 16) -> np.ndarray:
    """(records, n) window means of white (arw, V sqrt(s)), random walk (rrw, V/sqrt(s),
    started at the first window's start) and flicker (B, V) noise.

    The white noise is drawn per sample with the variance that gives arw^2 / T for the
    window mean; the random walk and each Gauss-Markov process are propagated exactly from
    one sample instant to the next (x <- x e^(-dt/tau) + sqrt(q (1 - e^(-2 dt/tau))) w)."""
    n = start.size
    t = sample_times(start, end, per_window)
    flat = t.ravel()
    steps = np.diff(np.concatenate(([start[0]], flat)))
    out = np.zeros((records, n * per_window))
    if arw:
        sd = arw / np.sqrt((end - start) / per_window)  # per sample
        out += rng.normal(size=(records, n * per_window)) * np.repeat(sd, per_window)
    if rrw:
        inc = rng.normal(size=(records, flat.size)) * (rrw * np.sqrt(steps))[None, :]
        out += np.cumsum(inc, axis=1)
    if flicker_b:
        taus = np.array(flicker_taus(flicker_tmin, flicker_tmax))
        q = flicker_b ** 2 * math.log(math.sqrt(10.0)) / math.pi
        x = rng.normal(size=(records, taus.size)) * math.sqrt(q)
        for i, dt in enumerate(steps):
            decay = np.exp(-dt / taus)
            x = x * decay + rng.normal(size=x.shape) * np.sqrt(q * -np.expm1(-2 * dt / taus))
            out[:, i] += x.sum(axis=1)
    return out.reshape(records, n, per_window).mean(axis=2)


def curve(theta: np.ndarray, heading_deg: float, amplitude: float = EARTH_AMPLITUDE_V,
          bias: float = 0.1) -> np.ndarray:
    return bias + amplitude * np.cos(theta - math.radians(heading_deg))


def err_arcsec(heading_deg: float, truth_deg: float) -> float:
    d = (heading_deg - truth_deg) % 360.0
    return (d - 360.0 if d > 180.0 else d) * 3600.0
