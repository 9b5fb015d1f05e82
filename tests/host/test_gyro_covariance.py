# SPDX-License-Identifier: Apache-2.0
"""The covariance of window means (nsfpga.estimation.gyro_covariance) against the Allan
variance of each term, against closed forms written out here, and against a Monte Carlo of
the processes themselves (synthetic_gyro, which steps each process in time)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from synthetic_gyro import window_means

from nsfpga.errors import InputError
from nsfpga.estimation import gyro_covariance as gc
from nsfpga.estimation.gyro_covariance import GyroNoise
from nsfpga.sim.scenario import load_scenario

FLOOR = math.sqrt(2.0 * math.log(2.0) / math.pi)  # 0.664

# Six windows: unequal lengths, gaps of several sizes, one pair back to back.
START = np.array([0.0, 0.7, 1.2, 3.0, 3.4, 9.0])
END = np.array([0.5, 1.2, 2.0, 3.3, 4.4, 9.5])


@pytest.mark.parametrize("tau", [0.5, 1.0, 3.2, 30.0, 600.0])
def test_allan_variance_of_white_and_random_walk(tau: float) -> None:
    assert gc.allan_variance(GyroNoise(arw_v_rt_s=2e-3), tau) == pytest.approx(4e-6 / tau,
                                                                               rel=1e-12)
    assert gc.allan_variance(GyroNoise(rrw_v_per_rt_s=3e-5), tau) == pytest.approx(
        9e-10 * tau / 3.0, rel=1e-9)


@pytest.mark.parametrize(("tau", "tol"), [(0.5, 0.04), (2.0, 0.012), (10.0, 0.01),
                                          (300.0, 0.01), (1e5, 0.01)])
def test_allan_floor_of_flicker(tau: float, tol: float) -> None:
    """Inside the band the sum of Gauss-Markov processes has the floor 0.664 B."""
    b = 6e-3
    adev = math.sqrt(gc.allan_variance(GyroNoise(bias_instability_v=b, flicker_tmin_s=0.05),
                                       tau))
    assert adev == pytest.approx(FLOOR * b, rel=tol)


def test_closed_forms_written_out() -> None:
    """The diagonal and the disjoint windows of each term against their textbook forms."""
    q, tau, k, n = 2.0, 0.8, 0.3, 1.5
    ou = gc.gauss_markov_covariance(START, END, q, tau)
    wn = gc.white_covariance(START, END, n)
    rw = gc.random_walk_covariance(START, END, k)
    t = END - START
    for i in range(START.size):
        x = t[i] / tau
        assert ou[i, i] == pytest.approx(2 * q * tau * tau * (math.exp(-x) + x - 1) / t[i] ** 2,
                                         rel=1e-12)
        assert wn[i, i] == pytest.approx(n * n / t[i], rel=1e-14)
        assert rw[i, i] == pytest.approx(k * k * (START[i] + t[i] / 3.0), rel=1e-12)
        for j in range(i + 1, START.size):
            gap = START[j] - END[i]
            want = q * tau * tau * math.exp(-gap / tau) * (1 - math.exp(-t[i] / tau)) * (
                1 - math.exp(-t[j] / tau)) / (t[i] * t[j])
            assert ou[i, j] == pytest.approx(want, rel=1e-10)
            assert ou[j, i] == pytest.approx(ou[i, j], rel=1e-14)
            assert wn[i, j] == 0.0
            assert rw[i, j] == pytest.approx(k * k * 0.5 * (START[i] + END[i]), rel=1e-12)


def test_slow_process_is_accurate() -> None:
    """A process far slower than the windows: the series of phi, no cancellation."""
    tau = 1e7
    c = gc.gauss_markov_covariance(START, END, 1.0, tau)
    t = END - START
    for i in range(START.size):
        x = t[i] / tau
        diag = 2.0 * (x * x / 2 - x ** 3 / 6 + x ** 4 / 24) / (x * x)
        assert c[i, i] == pytest.approx(diag, rel=1e-13)
        for j in range(i + 1, START.size):
            want = tau * tau * math.exp(-(START[j] - END[i]) / tau) * math.expm1(
                -t[i] / tau) * math.expm1(-t[j] / tau) / (t[i] * t[j])
            assert c[i, j] == pytest.approx(want, rel=1e-12)


def _mc_check(noise: GyroNoise, records: int, seed: int, **gen: float) -> None:
    rng = np.random.default_rng(seed)
    m = window_means(rng, records, START, END, per_window=32, **gen)
    got = np.cov(m, rowvar=False)
    want = gc.window_covariance(START, END, noise)
    d = np.sqrt(np.diag(want))
    se = np.sqrt((np.outer(d, d) ** 2 + want ** 2) / records)
    assert np.max(np.abs(got - want) / se) < 5.0, (got, want)


def test_monte_carlo_white() -> None:
    _mc_check(GyroNoise(arw_v_rt_s=1.0), 6000, 1, arw=1.0)


def test_monte_carlo_random_walk() -> None:
    _mc_check(GyroNoise(rrw_v_per_rt_s=1.0), 6000, 2, rrw=1.0)


def test_monte_carlo_flicker_and_all_terms() -> None:
    """Flicker with a band that starts below the window and ends beyond the seek."""
    _mc_check(GyroNoise(bias_instability_v=1.0, flicker_tmin_s=0.05, flicker_tmax_s=1e4),
              6000, 3, flicker_b=1.0, flicker_tmin=0.05, flicker_tmax=1e4)
    noise = GyroNoise(arw_v_rt_s=0.4, bias_instability_v=1.0, rrw_v_per_rt_s=0.3,
                      flicker_tmin_s=0.05, flicker_tmax_s=1e4)
    _mc_check(noise, 6000, 4, arw=0.4, rrw=0.3, flicker_b=1.0, flicker_tmin=0.05,
              flicker_tmax=1e4)


def test_monte_carlo_one_fast_process() -> None:
    """One Gauss-Markov process with a time constant of the order of the windows."""
    rng = np.random.default_rng(5)
    q, tau, records, per = 2.0, 0.3, 6000, 32
    from synthetic_gyro import sample_times

    t = sample_times(START, END, per).ravel()
    x = rng.normal(size=records) * math.sqrt(q)
    prev = t[0]
    out = np.empty((records, t.size))
    for i, ti in enumerate(t):
        dt = ti - prev
        x = x * math.exp(-dt / tau) + rng.normal(size=records) * math.sqrt(
            q * (1 - math.exp(-2 * dt / tau)))
        out[:, i] = x
        prev = ti
    m = out.reshape(records, START.size, per).mean(axis=2)
    want = gc.gauss_markov_covariance(START, END, q, tau)
    d = np.sqrt(np.diag(want))
    se = np.sqrt((np.outer(d, d) ** 2 + want ** 2) / records)
    assert np.max(np.abs(np.cov(m, rowvar=False) - want) / se) < 5.0


# ------------------------------------------------------------------------ descriptions

def test_description_from_scenario() -> None:
    paper = gc.from_scenario(load_scenario("paper"))
    assert paper.white_only
    assert paper.arw_v_rt_s / math.sqrt(0.5) == pytest.approx(2.1e-3, rel=1e-12)
    dtg = load_scenario("dtg-warmup")
    noise = gc.load_gyro_noise("dtg-warmup")
    s = dtg.gyro.scale_v_per_deg_h
    assert noise.bias_instability_v == pytest.approx(s * dtg.gyro.bias_instability_deg_h)
    assert noise.rrw_v_per_rt_s == pytest.approx(s * dtg.gyro.rrw_deg_h_rt_h / 60.0)
    assert noise.flicker_tmin_s == pytest.approx(0.1 * dtg.turntable.window_s)
    assert "dtg-warmup" in noise.source
    assert noise.trend_degree == 2  # a warm-up: the fit's drift needs its curvature
    assert gc.load_gyro_noise("nav-fog").trend_degree == 0


def test_description_from_allan_json(tmp_path: Path) -> None:
    """The keys of nsfpga allan --json: a term the record did not show (null) is 0."""
    doc = {"rate_unit": "deg/h", "scale_v_per_deg_h": 0.3, "arw_deg_rt_h": 0.002,
           "bias_instability_deg_h": 0.003, "rrw_deg_h_rt_h": None,
           "drift_deg_h_per_h": None}
    p = tmp_path / "allan.json"
    p.write_text(json.dumps(doc))
    noise = gc.load_gyro_noise(str(p))
    assert noise.arw_v_rt_s == pytest.approx(0.3 * 0.002 * 60.0)
    assert noise.bias_instability_v == pytest.approx(0.3 * 0.003)
    assert noise.rrw_v_per_rt_s == 0.0
    assert noise.trend_degree == 0  # drift null: not shown
    assert gc.from_description({**doc, "drift_deg_h_per_h": 0.01}).trend_degree == 1
    volts = {"rate_unit": "V", "arw_v_rt_s": 1e-3, "bias_instability_v": None,
             "rrw_v_per_rt_s": 2e-6, "arw_deg_rt_h": None}
    n2 = gc.from_description(volts)
    assert (n2.arw_v_rt_s, n2.bias_instability_v, n2.rrw_v_per_rt_s) == (1e-3, 0.0, 2e-6)


@pytest.mark.parametrize(("doc", "needle"), [
    ({"scale_v_per_deg_h": 0.3, "arw_deg_rt_h": 0.002}, "missing key(s) "
     "bias_instability_deg_h, rrw_deg_h_rt_h"),
    ({"arw_deg_rt_h": 0.002, "bias_instability_deg_h": 0, "rrw_deg_h_rt_h": 0},
     "missing key(s) scale_v_per_deg_h"),
    ({"scale_v_per_deg_h": None, "arw_deg_rt_h": 0.002, "bias_instability_deg_h": 0,
      "rrw_deg_h_rt_h": 0}, "scale_v_per_deg_h must be a number > 0"),
    ({"scale_v_per_deg_h": 0.3, "arw_deg_rt_h": None, "bias_instability_deg_h": None,
      "rrw_deg_h_rt_h": None}, "has no noise"),
    ({"scale_v_per_deg_h": 0.3, "arw_deg_rt_h": -1, "bias_instability_deg_h": 0,
      "rrw_deg_h_rt_h": 0}, "arw_deg_rt_h must be a number >= 0"),
    ({"rate_unit": "V", "arw_v_rt_s": 1e-3}, "missing key(s) bias_instability_v"),
    ([1, 2], "must be a JSON object"),
])
def test_bad_descriptions(doc: object, needle: str) -> None:
    with pytest.raises(InputError, match=None) as info:
        gc.from_description(doc)  # type: ignore[arg-type]
    assert needle in str(info.value)
    assert "\n" not in str(info.value)


def test_bad_description_files(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        gc.load_gyro_noise(str(tmp_path / "none.json"))
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(InputError, match="not a JSON file"):
        gc.load_gyro_noise(str(bad))
    with pytest.raises(InputError, match="unknown scenario"):
        gc.load_gyro_noise("no-such-scenario")
