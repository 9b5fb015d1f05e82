# SPDX-License-Identifier: Apache-2.0
"""The Allan fit against synthetic gyro rates of known noise terms.

The rates are built independently of the simulator: white rate noise from a normal
generator, flicker from allantools' Kasdin generator (its own expected ADEV sets the level),
rate random walk as a cumulative sum, drift as a ramp; the truth is the IEEE 952 level of
each (docs/scenarios.md).
"""

from __future__ import annotations

import math

import allantools
import numpy as np
import pytest

from nsfpga.errors import InputError
from nsfpga.estimation import allan


def white(rng: np.random.Generator, n: int, tau0: float, arw: float) -> np.ndarray:
    """Window-mean rates (deg/h) of white rate noise N (deg/sqrt(h)):
    sigma(tau0) = N / sqrt(tau0_h)."""
    return rng.normal(size=n) * arw * 60.0 / math.sqrt(tau0)


def flicker(n: int, tau0: float, bias_instability: float, seed: int) -> np.ndarray:
    """Flicker rate noise with the Allan floor 0.664 B (Kasdin's FFM phase, differenced)."""
    np.random.seed(seed)
    nz = allantools.noise_kasdin.Noise(nr=1 << (n.bit_length() + 1), qd=1.0, b=-3)
    nz.generateNoise()
    y = np.diff(nz.time_series[: n + 1]) / tau0
    return y * (allan.FLICKER_FLOOR * bias_instability / nz.adev(tau0, 16 * tau0))


def random_walk(rng: np.random.Generator, n: int, tau0: float, rrw: float) -> np.ndarray:
    """Rate random walk K (deg/h/sqrt(h)): sigma(tau) = K sqrt(tau_h / 3)."""
    return np.cumsum(rng.normal(size=n)) * rrw / 60.0 * math.sqrt(tau0)


def fit(y: np.ndarray, tau0: float, unit: str = "deg/h") -> allan.AllanFit:
    return allan.fit_terms(allan.allan_curve(y, tau0), unit)


def test_white_noise_alone() -> None:
    rng = np.random.default_rng(1)
    y = white(rng, 1 << 15, 0.5, 0.05)
    f = fit(y, 0.5)
    assert f.value("arw") == pytest.approx(0.05, rel=0.03)
    for name in ("bias_instability", "rrw", "drift"):
        t = f.terms[name]
        assert t.value is None and "arw dominates" in t.why and t.upper_bound > 0
    # the measured points lie on the -1/2 slope: sigma(tau) = N / sqrt(tau_h)
    expect = 0.05 * 60.0 / np.sqrt(f.curve.taus_s)
    assert np.allclose(f.curve.adev[:10], expect[:10], rtol=0.1)


def test_white_flicker_and_random_walk() -> None:
    n, tau0 = 1 << 16, 1.0
    rng = np.random.default_rng(3)
    y = white(rng, n, tau0, 0.05) + flicker(n, tau0, 0.5, 0) + random_walk(rng, n, tau0, 1.0)
    f = fit(y, tau0)
    assert f.value("arw") == pytest.approx(0.05, rel=0.03)
    assert f.value("bias_instability") == pytest.approx(0.5, rel=0.15)
    assert f.value("rrw") == pytest.approx(1.0, rel=0.35)
    for name in ("arw", "bias_instability", "rrw"):
        t = f.terms[name]
        assert 0 < t.uncertainty < 0.5 * t.value
    assert f.terms["drift"].value is None
    # the model curve follows the data within the points' own scatter
    assert np.all(np.abs(f.model_adev / f.curve.adev - 1) < 3 * np.sqrt(1 / (2 * f.edf)) + 0.02)


def test_drift_and_volts() -> None:
    """A ramp of 1 deg/h/h shows on the +1 slope; the same data in volts (scale 0.3 V per
    deg/h) give the same terms in volt units."""
    n, tau0 = 20000, 1.0
    rng = np.random.default_rng(7)
    t_h = np.arange(n) * tau0 / 3600.0
    y = white(rng, n, tau0, 0.05) + 1.0 * t_h
    f = fit(y, tau0)
    assert f.value("drift") == pytest.approx(1.0, rel=0.2)
    assert f.value("arw") == pytest.approx(0.05, rel=0.05)
    fv = fit(y * 0.3, tau0, unit="V")
    assert fv.terms["drift"].unit == "V/s" and fv.terms["arw"].unit == "V sqrt(s)"
    assert fv.value("drift") == pytest.approx(f.value("drift") * 0.3 / 3600.0, rel=1e-6)
    assert fv.value("arw") == pytest.approx(f.value("arw") * 60.0 * 0.3, rel=1e-6)
    rep = allan.report(fv)
    assert rep["rate_unit"] == "V" and rep["drift_v_per_s"] == fv.value("drift")
    assert rep["bias_instability_v"] is None and rep["bias_instability_v_why"]


def test_report_keys_are_the_scenario_keys() -> None:
    rng = np.random.default_rng(5)
    rep = allan.report(fit(white(rng, 4000, 0.5, 0.1), 0.5))
    for key in ("arw_deg_rt_h", "bias_instability_deg_h", "rrw_deg_h_rt_h", "drift_deg_h_per_h"):
        assert key in rep and f"{key}_uncertainty" in rep
    assert rep["arw_deg_rt_h"] == pytest.approx(0.1, rel=0.05)
    assert rep["rrw_deg_h_rt_h"] is None and "too short" in rep["rrw_deg_h_rt_h_why"]
    assert rep["record_s"] == 2000.0 and len(rep["taus_s"]) == len(rep["adev"])


@pytest.mark.parametrize("bad", [np.zeros(10), np.array([1.0, math.nan] * 40)])
def test_bad_series(bad: np.ndarray) -> None:
    with pytest.raises(InputError):
        allan.allan_curve(bad, 1.0)


def test_constant_rate_cannot_be_fitted() -> None:
    with pytest.raises(InputError, match="non-constant"):
        fit(np.full(1000, 3.0), 1.0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_uncertainty_over_many_decades(seed: int) -> None:
    """Long windows make 1/tau .. tau^2 span twenty decades: every reported term still has
    an uncertainty of the size its scatter has (once a pseudo-inverse dropped it to 1e-28)."""
    n, tau0 = 20000, 5.0
    rng = np.random.default_rng(seed)
    y = white(rng, n, tau0, 0.002) + flicker(n, tau0, 0.003, seed)
    f = fit(y, tau0)
    arw = f.terms["arw"]
    assert arw.value == pytest.approx(0.002, rel=0.05)
    assert 0.1 * arw.value * math.sqrt(2.0 / n) < arw.uncertainty < 0.05 * arw.value
    for t in f.terms.values():
        if t.value is not None:
            assert t.uncertainty > 1e-3 * t.value, (t.name, t.value, t.uncertainty)
