# SPDX-License-Identifier: Apache-2.0
"""The plant's gyro error generators (sim/gyro_model.h), each on its own, against the Allan
deviation it must give.

The driver sim/tb/gyro_model_tb.cpp is built with g++ once into build/sim-tb/ (keyed by a
hash of the sources and the flags; a file lock serialises pytest workers) and writes a
sample series of one process; allantools computes its overlapping Allan deviation (OADEV),
which is compared with the analytic one:

- white (ARW N, as the plant sizes it per sample for a window of window_s):
  sigma(tau) = N / sqrt(tau_h)
- flicker (bias instability B): the exact Allan deviation of the sampled sum of
  Gauss-Markov processes, which itself lies within 3.5 % of the floor 0.664 B from 8 times
  the shortest time constant on; and against an independent generator,
  ``allantools.Noise`` (Kasdin and Walter's power-law filter, flicker FM)
- rate random walk K: the exact discrete sigma^2 = K^2 dt_h (2 m^2 + 1) / (6 m), within
  2 % of K sqrt(tau_h / 3) from m = 4 on
- drift D: exactly D tau_h / sqrt(2); warm-up and ringing: their formulas, sample for sample

Tolerances: one realisation's OADEV scatters about its expectation with a relative standard
deviation of about c sqrt(tau / T) (T the record length; c measured from 20 realisations:
0.4-0.8 white, 0.5-0.7 flicker, 0.65-0.95 random walk). Each check averages the Allan
variance of R independent realisations (seeds) and allows 4 sqrt(tau / T) / sqrt(R) (c
taken as 1) plus 1 %, at averaging times up to T / 64; a failure is a wrong level or slope,
not bad luck.
"""

from __future__ import annotations

import fcntl
import hashlib
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

try:
    import allantools
except ImportError:  # pragma: no cover - requirements.txt pins it
    pytest.fail("allantools is not installed: pip install -r requirements.txt", pytrace=False)

ROOT = Path(__file__).resolve().parents[2]
SIM = ROOT / "sim"
BUILD = ROOT / "build" / "sim-tb"
SOURCES = ("gyro_model.cpp", "tb/gyro_model_tb.cpp")
CXXFLAGS = ("-O2", "-std=c++17", "-Wall", "-Wextra", "-Werror")
FLOOR = np.sqrt(2.0 * np.log(2.0) / np.pi)  # the flicker floor per unit B: 0.664
RATIO = np.sqrt(10.0)  # the plant's flicker: two Gauss-Markov processes a decade
N = 2**18  # samples per realisation
REALISATIONS = 4


def build_tb() -> Path:
    cxx = shutil.which("g++")
    if cxx is None:
        pytest.fail("g++ not found (make setup installs it)")
    h = hashlib.sha256(" ".join((cxx, *CXXFLAGS)).encode())
    for name in ("gyro_model.h", *SOURCES):
        h.update(name.encode())
        h.update((SIM / name).read_bytes())
    exe = BUILD / f"gyro_model_tb-{h.hexdigest()[:12]}"
    BUILD.mkdir(parents=True, exist_ok=True)
    with open(BUILD / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not exe.exists():
            tmp = exe.with_suffix(".tmp")
            cmd = [cxx, *CXXFLAGS, "-I", str(SIM), *(str(SIM / s) for s in SOURCES), "-o",
                   str(tmp)]
            res = subprocess.run(cmd, capture_output=True, text=True)
            assert res.returncode == 0, f"{' '.join(cmd)}\n{res.stderr}"
            tmp.replace(exe)
    return exe


@pytest.fixture(scope="module")
def tb() -> Path:
    return build_tb()


def series(tb: Path, tmp: Path, n: int, dt: float, seed: int, *process: object
           ) -> tuple[np.ndarray, list[float]]:
    """The tb's series and the flicker's time constants (if it printed them)."""
    out = tmp / f"s{seed}.bin"
    res = subprocess.run([str(tb), str(out), str(n), repr(dt), str(seed), *map(str, process)],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    taus = [float(v) for line in res.stdout.splitlines() if line.startswith("tau ")
            for v in line.split()[1:]]
    y = np.fromfile(out, dtype=np.float64)
    assert y.size == n
    return y, taus


def mean_oadev(tb: Path, tmp: Path, dt: float, ms: np.ndarray, *process: object,
               realisations: int = REALISATIONS) -> tuple[np.ndarray, list[float]]:
    """OADEV at tau = m dt of the mean Allan variance of independent realisations."""
    avar = np.zeros(ms.size)
    taus: list[float] = []
    for seed in range(1, realisations + 1):
        y, taus = series(tb, tmp, N, dt, seed, *process)
        got, dev, _err, _n = allantools.oadev(y, rate=1.0 / dt, data_type="freq",
                                              taus=ms * dt)
        assert np.allclose(got, ms * dt)
        avar += dev**2
    return np.sqrt(avar / realisations), taus


def tolerance(ms: np.ndarray, realisations: int = REALISATIONS) -> np.ndarray:
    return 4.0 * np.sqrt(ms / N) / np.sqrt(realisations) + 0.01


def averaging_factors(lo: int = 1) -> np.ndarray:
    return np.unique(np.round(np.logspace(np.log10(lo), np.log10(N / 64), 14)).astype(int))


def avar_sampled(acov, ms: np.ndarray) -> np.ndarray:
    """Exact Allan variance of averages of m samples of a stationary series whose
    autocovariance at lag k is acov(k) (k an array)."""
    out = []
    for m in ms:
        k = np.arange(1, m)
        var = m * acov(np.zeros(1))[0] + 2.0 * np.sum((m - k) * acov(k))
        d = np.arange(1, 2 * m)
        cov = np.sum(np.minimum(d, 2 * m - d) * acov(d))
        out.append((var - cov) / m**2)
    return np.array(out)


def gm_sum_acov(taus: list[float], q: float, dt: float):
    t = np.array(taus)[:, None]
    return lambda k: q * np.exp(-np.asarray(k, dtype=float)[None, :] * dt / t).sum(axis=0)


def check(measured: np.ndarray, expected: np.ndarray, ms: np.ndarray, what: str) -> None:
    rel = measured / expected - 1.0
    tol = tolerance(ms)
    bad = np.abs(rel) > tol
    assert not bad.any(), (f"{what}: OADEV off by {np.round(rel[bad] * 100, 1)} % at "
                           f"m = {ms[bad]} (allowed {np.round(tol[bad] * 100, 1)} %)")


# ------------------------------------------------------------------------ the processes

def test_white_noise_per_window(tb: Path, tmp_path: Path) -> None:
    arw, window_s, samples = 0.002, 0.5, 16  # the navigation FOG's ARW, the simulator's window
    dt = window_s / samples
    ms = averaging_factors(samples)  # from one window on
    adev, _ = mean_oadev(tb, tmp_path, dt, ms, "white", arw, window_s, samples)
    check(adev, arw / np.sqrt(ms * dt / 3600.0), ms, "white")
    # a window mean has the scenario's noise: ARW x 60 / sqrt(window_s) deg/h
    y, _ = series(tb, tmp_path, N, dt, 7, "white", arw, window_s, samples)
    means = y.reshape(-1, samples).mean(axis=1)
    assert means.std(ddof=1) == pytest.approx(arw * 60.0 / np.sqrt(window_s), rel=0.03)


def test_flicker_floor(tb: Path, tmp_path: Path) -> None:
    b, dt, t_min, t_max = 1.0, 1.0, 1.0, 1.0e6
    ms = averaging_factors()
    adev, taus = mean_oadev(tb, tmp_path, dt, ms, "flicker", b, t_min, t_max, RATIO)
    # the band: log-spaced time constants from t_min to t_max, two a decade
    assert taus[0] == t_min and len(taus) == 13
    assert np.allclose(np.diff(np.log(taus)), np.log(RATIO))
    q = b * b * np.log(RATIO) / np.pi  # each process's variance
    exact = np.sqrt(avar_sampled(gm_sum_acov(taus, q, dt), ms))
    check(adev, exact, ms, "flicker vs its exact Allan deviation")
    # and the model is flicker: its Allan deviation is the floor 0.664 B inside the band
    inside = ms >= 8 * t_min / dt
    assert np.all(np.abs(exact[inside] / (FLOOR * b) - 1.0) < 0.035), exact / (FLOOR * b)
    slope = np.polyfit(np.log(ms[inside]), np.log(adev[inside]), 1)[0]
    assert abs(slope) < 0.03, f"flicker OADEV slope {slope:.3f}, not 0"


def test_flicker_against_kasdin(tb: Path, tmp_path: Path) -> None:
    """The plant's flicker and Kasdin's (allantools.Noise, flicker FM) set to the same
    floor give the same Allan deviation: level and shape."""
    b, dt = 0.003, 1.0  # the navigation FOG's bias instability, deg/h
    ms = averaging_factors(16)  # where the plant's band (from dt on) is within 2 % of flat
    ours, _ = mean_oadev(tb, tmp_path, dt, ms, "flicker", b, dt, 1.0e6, RATIO)
    noise = allantools.Noise(nr=N, qd=1.0, b=-3)  # b = -3: phase PSD f^-3, flicker FM
    noise = allantools.Noise(nr=N, qd=(FLOOR * b / noise.adev(dt, 10.0)) ** 2, b=-3)
    assert noise.adev(dt, 1000.0) == pytest.approx(FLOOR * b)  # its analytic ADEV: the floor
    rng_state = np.random.get_state()
    np.random.seed(20240611)
    try:
        avar = np.zeros(ms.size)
        for _ in range(REALISATIONS):
            noise.generateNoise()  # a phase series (the integral of the rate)
            _t, dev, _e, _n = allantools.oadev(noise.time_series, rate=1.0 / dt,
                                               data_type="phase", taus=ms * dt)
            avar += dev**2
    finally:
        np.random.set_state(rng_state)
    kasdin = np.sqrt(avar / REALISATIONS)
    check(kasdin, np.full(ms.size, FLOOR * b), ms, "kasdin vs the floor")
    rel = ours / kasdin - 1.0
    tol = np.sqrt(2.0) * tolerance(ms) + 0.02  # both scatter; our band's edge
    assert np.all(np.abs(rel) < tol), f"ours / kasdin - 1: {np.round(rel, 3)} at m = {ms}"
    for what, dev in (("ours", ours), ("kasdin", kasdin)):
        slope = np.polyfit(np.log(ms), np.log(dev), 1)[0]
        assert abs(slope) < 0.04, f"{what}: OADEV slope {slope:.3f}"


def test_rate_random_walk(tb: Path, tmp_path: Path) -> None:
    k, dt = 0.5, 1.0  # deg/h/sqrt(h)
    ms = averaging_factors()
    adev, _ = mean_oadev(tb, tmp_path, dt, ms, "rrw", k)
    s2 = k * k * dt / 3600.0
    exact = np.sqrt(s2 * (2 * ms**2 + 1) / (6 * ms))
    check(adev, exact, ms, "rate random walk")
    analytic = k * np.sqrt(ms * dt / 3600.0 / 3.0)
    assert np.all(np.abs(exact[ms >= 4] / analytic[ms >= 4] - 1) < 0.02)
    slope = np.polyfit(np.log(ms[ms >= 4]), np.log(adev[ms >= 4]), 1)[0]
    assert slope == pytest.approx(0.5, abs=0.05)


def test_drift(tb: Path, tmp_path: Path) -> None:
    d, dt = 2.0, 1.0  # deg/h per hour
    y, _ = series(tb, tmp_path, 4096, dt, 1, "drift", d)
    assert np.allclose(y, d * np.arange(1, 4097) * dt / 3600.0, rtol=1e-14, atol=0)
    ms = np.array([1, 4, 16, 64, 256])
    _t, adev, _e, _n = allantools.oadev(y, rate=1.0 / dt, data_type="freq", taus=ms * dt)
    assert np.allclose(adev, d * ms * dt / 3600.0 / np.sqrt(2.0), rtol=1e-9)


def test_warmup_and_ringing(tb: Path, tmp_path: Path) -> None:
    dt = 0.01
    t = np.arange(1, 10001) * dt
    y, _ = series(tb, tmp_path, t.size, dt, 1, "warmup", 0.3, 60.0)
    assert np.allclose(y, 0.3 * np.exp(-t / 60.0), rtol=1e-13, atol=0)
    y, _ = series(tb, tmp_path, t.size, dt, 1, "ring", 0.5, 2.0, 0.8)
    assert np.allclose(y, 0.5 * np.exp(-t / 0.8) * np.sin(2 * np.pi * 2.0 * t),
                       rtol=1e-12, atol=1e-15)


def test_streams_are_independent(tb: Path, tmp_path: Path) -> None:
    """Every random process has its own stream: switching one on changes no other's
    numbers, so a scenario with a term off draws exactly what it drew before."""
    n, dt, b, k = 20000, 0.5, 0.01, 0.02
    flick, taus = series(tb, tmp_path, n, dt, 3, "flicker", b, 0.05, 1.0e7, RATIO)
    rrw, _ = series(tb, tmp_path, n, dt, 3, "rrw", k)
    both, taus2 = series(tb, tmp_path, n, dt, 3, "errors", b, k, 0.0, 0.0, 0.0)
    assert taus2 == taus  # the plant's default band (scenario.FLICKER_TMIN/TMAX at 0.5 s)
    assert np.allclose(both, flick + rrw, rtol=0, atol=1e-15)
    only_rrw, _ = series(tb, tmp_path, n, dt, 3, "errors", 0.0, k, 0.0, 0.0, 0.0)
    assert np.array_equal(only_rrw, rrw)
    full, _ = series(tb, tmp_path, n, dt, 3, "errors", b, k, 0.05, 0.3, 600.0)
    t = np.arange(1, n + 1) * dt
    assert np.allclose(full, flick + rrw + 0.05 * t / 3600 + 0.3 * np.exp(-t / 600.0),
                       rtol=0, atol=1e-14)
    other, _ = series(tb, tmp_path, n, dt, 4, "errors", b, k, 0.0, 0.0, 0.0)
    assert not np.allclose(other, both)  # and the seed matters


def test_plant_flicker_band() -> None:
    """The band the scenarios give the plant (a tenth of a window to 1e7 s) holds the
    floor from one window (0.5 s) to beyond the longest record."""
    from nsfpga.sim.scenario import FLICKER_TMAX_S, FLICKER_TMIN_WINDOWS

    window_s, samples = 0.5, 16
    t_min = FLICKER_TMIN_WINDOWS * window_s
    taus = t_min * RATIO ** np.arange(40)
    taus = taus[taus <= FLICKER_TMAX_S * RATIO**0.01]
    q = np.log(RATIO) / np.pi
    dt = window_s / samples  # the simulator's samples, averaged into windows
    exact = np.sqrt(avar_sampled(gm_sum_acov(list(taus), q, dt), np.array([16, 32, 64])))
    assert np.all(np.abs(exact / FLOOR - 1) < np.array([0.04, 0.025, 0.015])), exact / FLOOR
    tau = np.logspace(1, 5.5, 10)  # 10 s .. 3.7 days: the continuous-time formula
    x = tau[None, :] / taus[:, None]
    avar = (2 * q * taus[:, None] / tau[None, :]
            * (1 - (3 - 4 * np.exp(-x) + np.exp(-2 * x)) / (2 * x))).sum(axis=0)
    assert np.all(np.abs(np.sqrt(avar) / FLOOR - 1) < 0.015), np.sqrt(avar) / FLOOR
