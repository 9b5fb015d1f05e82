# SPDX-License-Identifier: Apache-2.0
"""The least-squares models (nsfpga.estimation.models) on synthetic seeks made here from
the mathematics: the curve, a drift in time, harmonics of theta, and noise from
synthetic_gyro (white, flicker, random walk stepped in time). Each model recovers the
heading; its sigma is right (z-scores of a few hundred records); ls is fit_ls exactly;
gls with white noise is weighted least squares; auto picks the model the data have."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from synthetic_gyro import curve, err_arcsec, plan_windows, uniform, window_means

from nsfpga import api
from nsfpga.errors import InputError
from nsfpga.estimation import models
from nsfpga.estimation.gyro_covariance import GyroNoise, window_covariance
from nsfpga.estimation.ls import ARCSEC_PER_RAD, fit_ls
from nsfpga.estimation.models import Terms, WindowTimes, fit_model, plan_times
from nsfpga.io.records import RecordWriter
from nsfpga.options import ModelOptions, OptionError

N = 90
WHITE_V = 2.1e-3
START, END = plan_windows(N)
TIMES = WindowTimes(START, END, "test plan")
THETA = uniform(N)
MID = 0.5 * (START + END)
DTG = GyroNoise(arw_v_rt_s=WHITE_V * math.sqrt(0.5), bias_instability_v=6.07e-3,
                rrw_v_per_rt_s=2.53e-5, flicker_tmin_s=0.05)


def drift_v(a1: float, a2: float, t: np.ndarray = MID) -> np.ndarray:
    """A warm-up-like trend: a1 (1 - e^(-t / 600 s)) + a2 (t / 300 s)^2, volts."""
    return a1 * -np.expm1(-t / 600.0) + a2 * (t / 300.0) ** 2


def harmonics_v(theta: np.ndarray, c2: float, s2: float, c3: float, s3: float) -> np.ndarray:
    return (c2 * np.cos(2 * theta) + s2 * np.sin(2 * theta) + c3 * np.cos(3 * theta)
            + s3 * np.sin(3 * theta))


# ------------------------------------------------------------------------ ls is today's

def test_ls_is_fit_ls_exactly() -> None:
    rng = np.random.default_rng(1)
    for n in (4, 7, 90):
        theta = uniform(n) + rng.normal(0, 1e-4, n)
        y = curve(theta, 123.4) + rng.normal(0, WHITE_V, n)
        base = fit_ls(theta, y)
        got = fit_model(theta, y, "ls")
        for f in dataclasses.fields(base):
            if f.name != "residuals":
                assert getattr(got, f.name) == getattr(base, f.name), f.name
        assert np.array_equal(got.residuals, base.residuals)
        assert got.model == "ls" and got.model_terms == ("bias", "cos", "sin")


def _records_file(tmp_path: Path, y: np.ndarray, meta: dict | None = None) -> Path:
    cpr = 460_800
    enc = np.floor(np.arange(y.size) * cpr / y.size + 0.5).astype(np.int64) % cpr
    lsb = 10.0 / 2 ** 23
    with RecordWriter("sim", cpr=cpr, adc_fs_v=10.0, folder=tmp_path, meta=meta) as w:
        for i, (e, v) in enumerate(zip(enc, y, strict=True)):
            s = round(v / lsb * 16)
            w.write(i, int(e), 16, s, s * s // 16, t_s=3.2 * i)
    return w.path


def test_fit_records_ls_report_unchanged(tmp_path: Path) -> None:
    """The default report is today's, key for key and value for value, plus the model's
    name and terms."""
    rng = np.random.default_rng(2)
    path = _records_file(tmp_path, curve(THETA, 200.0) + rng.normal(0, WHITE_V, N))
    default = api.fit_records(path).report
    ls = api.fit_records(path, model="ls").report
    assert default == ls
    assert default["model"] == "ls" and default["model_terms"] == ["bias", "cos", "sin"]
    recs = api.load_records(path)
    base = fit_ls(recs.theta_rad, recs.gyro_v).as_dict()
    for key, value in base.items():
        assert default[key] == value, key


# ------------------------------------------------------------------------ recovery

@pytest.mark.parametrize("heading", [0.0, 87.3, 194.9167, 359.999])
def test_each_model_recovers_the_heading_noise_free(heading: float) -> None:
    y = curve(THETA, heading)
    dr = y + drift_v(0.09, 0.004)
    y_d = y + 0.02 * (MID / 300.0) - 0.01 * (MID / 300.0) ** 2 + 0.003 * (MID / 300.0) ** 3
    hm = y + harmonics_v(THETA, 3e-3, -2e-3, 1e-3, 4e-3)
    cases = [("ls", y, {}), ("drift", y_d, {"drift_degree": 3}),
             ("harmonic", hm, {"harmonics": 3}), ("gls", y_d, {"drift_degree": 3}),
             ("gls", y, {}), ("auto", hm, {}), ("drift", dr, {})]
    for model, data, kw in cases:
        noise = DTG if model == "gls" else None
        fit = fit_model(THETA, data, model, times=TIMES, noise=noise, **kw)
        tol = 1e-6 if model != "drift" or kw else 5.0  # the exp trend: degree 2 is close
        assert abs(err_arcsec(fit.heading_deg, heading)) < tol, (model, kw, fit.heading_deg)


def test_drift_and_harmonic_terms_and_coefficients() -> None:
    y = curve(THETA, 30.0, bias=0.25) + harmonics_v(THETA, 3e-3, -2e-3, 1e-3, 4e-3)
    fit = fit_model(THETA, y, "harmonic", harmonics=3)
    assert fit.model_terms == ("bias", "cos", "sin", "cos2", "sin2", "cos3", "sin3")
    c = fit.coefficients
    assert c["bias"] == pytest.approx(0.25, abs=1e-12)
    assert (c["cos2"], c["sin2"], c["cos3"], c["sin3"]) == pytest.approx(
        (3e-3, -2e-3, 1e-3, 4e-3), abs=1e-12)
    d = fit_model(THETA, y, "drift", drift_degree=2, times=TIMES)
    assert d.model_terms == ("bias", "cos", "sin", "t1", "t2")
    assert d.details["drift_degree"] == 2


def test_time_columns_are_window_means() -> None:
    """<u^d> over each window, u on [-1, 1] across the seek."""
    cols = models.time_columns(TIMES, 3)
    lo, hi = START.min(), END.max()
    for k in (0, 41, 89):
        u = 2 * (np.linspace(START[k], END[k], 20001) - lo) / (hi - lo) - 1
        for d in (1, 2, 3):
            assert cols[k, d - 1] == pytest.approx(np.trapezoid(u ** d, u) / (u[-1] - u[0]),
                                                   rel=1e-9, abs=1e-12)


def test_gls_white_only_is_weighted_least_squares() -> None:
    """Windows of unequal length and white noise: gls = LS weighted by T_k / N^2, and its
    sigma the weighted normal equations' (no residual scaling)."""
    rng = np.random.default_rng(3)
    n = 36
    theta = uniform(n)
    length = np.where(np.arange(n) % 3 == 0, 1.5, 0.5)
    start = np.cumsum(np.concatenate(([2.7], (length + 2.7)[:-1])))
    times = WindowTimes(start, start + length, "unequal")
    arw = 2e-3
    y = curve(theta, 77.0) + rng.normal(size=n) * arw / np.sqrt(length) + 5e-3 * np.cos(
        2 * theta)
    fit = fit_model(theta, y, "gls", drift_degree=1, times=times,
                    noise=GyroNoise(arw_v_rt_s=arw))
    x = np.column_stack((np.ones(n), np.cos(theta), np.sin(theta),
                         models.time_columns(times, 1)))
    w = length / arw ** 2
    xtwx = x.T @ (x * w[:, None])
    beta = np.linalg.solve(xtwx, x.T @ (w * y))
    cov = np.linalg.inv(xtwx)
    a, b = beta[1], beta[2]
    assert fit.heading_deg == pytest.approx(math.degrees(math.atan2(b, a)) % 360, abs=1e-10)
    var = (b * b * cov[1, 1] - 2 * a * b * cov[1, 2] + a * a * cov[2, 2]) / (a * a + b * b) ** 2
    assert fit.sigma_arcsec == pytest.approx(math.sqrt(var) * ARCSEC_PER_RAD, rel=1e-9)
    assert fit.coefficients["bias"] == pytest.approx(beta[0], abs=1e-12)


def test_gls_likelihood_is_that_of_the_contrasts() -> None:
    """ln L of gls equals the Gaussian likelihood of the n - 1 Helmert contrasts."""
    rng = np.random.default_rng(4)
    e = window_means(rng, 1, START, END, arw=DTG.arw_v_rt_s, flicker_b=DTG.bias_instability_v,
                     rrw=DTG.rrw_v_per_rt_s)[0]
    y = curve(THETA, 10.0) + e
    fit = fit_model(THETA, y, "gls", drift_degree=1, times=TIMES, noise=DTG)
    c = window_covariance(START, END, DTG)
    q, _ = np.linalg.qr(np.column_stack((np.ones(N), rng.normal(size=(N, N - 1)))))
    k = q[:, 1:].T  # orthonormal rows orthogonal to the ones vector
    x = np.column_stack((np.cos(THETA), np.sin(THETA), models.time_columns(TIMES, 1)))
    kc = k @ c @ k.T
    kx, ky = k @ x, k @ y
    ki = np.linalg.inv(kc)
    beta = np.linalg.solve(kx.T @ ki @ kx, kx.T @ ki @ ky)
    r = ky - kx @ beta
    sign, logdet = np.linalg.slogdet(kc)
    want = -0.5 * ((N - 1) * math.log(2 * math.pi) + logdet + r @ ki @ r)
    assert fit.details["loglik"] == pytest.approx(want, rel=1e-8)
    assert (fit.coefficients["cos"], fit.coefficients["sin"]) == pytest.approx(
        tuple(beta[:2]), rel=1e-8)


# ------------------------------------------------------------------------ auto

def test_auto_picks_ls_on_white_and_drift_on_drifting_records() -> None:
    rng = np.random.default_rng(5)
    white = curve(THETA, 194.9167) + rng.normal(0, WHITE_V, N)
    fit = fit_model(THETA, white, "auto", times=TIMES)
    choice = fit.details["model_choice"]
    assert fit.model == "ls", choice["why"]
    assert choice["chosen"] == "ls" and choice["criterion"] == "bic"
    labels = [c["label"] for c in choice["candidates"]]
    assert labels[:2] == ["ls", "drift (degree 1)"] and "harmonic (K = 3)" in labels
    assert all("bic" in c and "aic" in c for c in choice["candidates"])
    assert "lowest BIC" in choice["why"]
    drifting = white + drift_v(0.09, 0.0)
    fit = fit_model(THETA, drifting, "auto", times=TIMES)
    assert fit.model == "drift", fit.details["model_choice"]["why"]
    assert fit.details["drift_degree"] >= 1
    assert abs(err_arcsec(fit.heading_deg, 194.9167)) < 4 * fit.sigma_arcsec
    harm = white + harmonics_v(THETA, 0.0, 0.0, 6e-3, 0.0)
    fit = fit_model(THETA, harm, "auto", times=TIMES, criterion="aic")
    assert fit.model == "harmonic" and fit.details["harmonics"] == 3


def test_auto_with_a_gyro_description_picks_gls_on_flicker() -> None:
    rng = np.random.default_rng(6)
    e = window_means(rng, 1, START, END, arw=DTG.arw_v_rt_s, flicker_b=DTG.bias_instability_v,
                     rrw=DTG.rrw_v_per_rt_s)[0]
    fit = fit_model(THETA, curve(THETA, 45.0) + e, "auto", times=TIMES, noise=DTG)
    assert fit.model == "gls", fit.details["model_choice"]["why"]
    assert fit.details["gyro_model"]["bias_instability_v"] == DTG.bias_instability_v


# ------------------------------------------------------------------------ z-scores

def _zscores(model: str, records: np.ndarray, headings: np.ndarray,
             **kw: object) -> np.ndarray:
    z = []
    for y, h in zip(records, headings, strict=True):
        fit = fit_model(THETA, y, model, times=TIMES, **kw)  # type: ignore[arg-type]
        z.append(err_arcsec(fit.heading_deg, h) / fit.sigma_arcsec)
    return np.array(z)


M = 300


def _headings(rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(0.0, 360.0, M)


def test_zscores_ls_white() -> None:
    rng = np.random.default_rng(10)
    h = _headings(rng)
    recs = np.array([curve(THETA, hh) for hh in h]) + rng.normal(0, WHITE_V, (M, N))
    assert 0.85 <= np.std(_zscores("ls", recs, h)) <= 1.2


def test_zscores_drift() -> None:
    """A warm-up and a quadratic of random size, the degree chosen per record."""
    rng = np.random.default_rng(11)
    h = _headings(rng)
    recs = np.array([curve(THETA, hh) + drift_v(rng.normal(0, 0.05), rng.normal(0, 5e-3))
                     for hh in h]) + rng.normal(0, WHITE_V, (M, N))
    z = _zscores("drift", recs, h)
    assert 0.85 <= np.std(z) <= 1.2
    assert 0.85 <= np.std(_zscores("drift", recs, h, drift_degree=2)) <= 1.2
    assert np.std(_zscores("ls", recs, h)) > 3.0  # the test has teeth: LS misses the drift


def test_zscores_auto_without_a_description() -> None:
    """A warm-up that auto sees (it picks drift), or none (it picks ls): the sigma of the
    chosen model is right."""
    rng = np.random.default_rng(15)
    h = _headings(rng)
    size = np.where(np.arange(M) % 2 == 0, 0.0, 1.0) * rng.normal(0, 0.2, M)
    recs = np.array([curve(THETA, hh) + drift_v(a, 0.0) for hh, a in zip(h, size, strict=True)]
                    ) + rng.normal(0, WHITE_V, (M, N))
    assert 0.85 <= np.std(_zscores("auto", recs, h)) <= 1.2


def test_zscores_harmonic() -> None:
    rng = np.random.default_rng(12)
    h = _headings(rng)
    recs = np.array([curve(THETA, hh) + harmonics_v(THETA, *rng.normal(0, 5e-3, 4))
                     for hh in h]) + rng.normal(0, WHITE_V, (M, N))
    assert 0.85 <= np.std(_zscores("harmonic", recs, h, harmonics=3)) <= 1.2


def test_zscores_gls_correlated_noise() -> None:
    """Flicker + random walk + white noise (a DTG): gls's sigma is right, LS's is not."""
    rng = np.random.default_rng(13)
    h = _headings(rng)
    e = window_means(rng, M, START, END, arw=DTG.arw_v_rt_s, flicker_b=DTG.bias_instability_v,
                     rrw=DTG.rrw_v_per_rt_s)
    recs = np.array([curve(THETA, hh) for hh in h]) + e
    z = _zscores("gls", recs, h, noise=DTG, drift_degree=0)
    assert 0.85 <= np.std(z) <= 1.2
    assert np.std(_zscores("ls", recs, h)) > 2.0


def test_zscores_gls_with_drift_and_auto() -> None:
    rng = np.random.default_rng(14)
    m = 150
    h = rng.uniform(0.0, 360.0, m)
    e = window_means(rng, m, START, END, arw=DTG.arw_v_rt_s, flicker_b=DTG.bias_instability_v,
                     rrw=DTG.rrw_v_per_rt_s)
    recs = np.array([curve(THETA, hh) + drift_v(0.09, 0.0) for hh in h]) + e
    assert 0.85 <= np.std(_zscores("gls", recs[:m], h, noise=DTG, drift_degree=2)) <= 1.2
    assert 0.85 <= np.std(_zscores("auto", recs[:m], h, noise=DTG)) <= 1.2


# ------------------------------------------------------------------------ errors

@pytest.mark.parametrize(("args", "kw", "needle"), [
    ((THETA[:6], curve(THETA[:6], 1.0)), {"model": "harmonic", "harmonics": 3},
     "model harmonic has 7 terms (bias, cos, sin, cos2, sin2, cos3, sin3); 6 positions are "
     "too few (at least 8)"),
    ((THETA[:5], curve(THETA[:5], 1.0)), {"model": "drift", "drift_degree": 2,
                                          "times": plan_times(5, 0.2, 2.5, 0.5)},
     "5 positions are too few (at least 6)"),
    ((THETA, curve(THETA, 1.0)), {"model": "drift"}, "needs each record's instrument time"),
    ((THETA, curve(THETA, 1.0)), {"model": "gls", "times": TIMES}, "needs a gyro description"),
    ((THETA, curve(THETA, 1.0)), {"model": "best"}, "unknown model 'best'"),
    ((THETA, curve(THETA, 1.0)), {"model": "harmonic", "harmonics": 1}, "harmonics >= 2"),
    ((THETA[::2].repeat(2), curve(THETA[::2].repeat(2), 1.0)),
     {"model": "harmonic", "harmonics": 24}, "cannot separate"),
])
def test_model_errors(args: tuple, kw: dict, needle: str) -> None:
    with pytest.raises(InputError) as info:
        fit_model(*args, **kw)
    assert needle in str(info.value)


@pytest.mark.parametrize(("kw", "field", "needle"), [
    ({"model": "best"}, "model", "must be one of ls, drift, harmonic, gls, auto"),
    ({"harmonics": 1}, "harmonics", "must be 2..32"),
    ({"model": "drift", "drift_degree": 0}, "drift_degree", "must be 1..8 for model drift"),
    ({"drift_degree": -1}, "drift_degree", "must be 0..8"),
    ({"criterion": "hqc"}, "criterion", "must be one of bic, aic"),
    ({"gyro_model": "no-such-scenario"}, "gyro_model", "unknown scenario"),
    ({"gyro_model": {"arw_deg_rt_h": 1}}, "gyro_model", "missing key(s)"),
])
def test_model_options_errors(kw: dict, field: str, needle: str) -> None:
    with pytest.raises(OptionError) as info:
        ModelOptions(**kw)
    assert info.value.field == field
    assert needle in str(info.value)


def test_plan_times_and_records_window_times() -> None:
    t = plan_times(3, 0.2, 2.5, 0.5)
    assert np.allclose(t.start_s, [2.7, 5.9, 9.1]) and np.allclose(t.end_s, [3.2, 6.4, 9.6])
    from_meta = api.records_window_times({"index_s": "1", "settle_s": "2", "window_s": "1"}, 2)
    assert np.allclose(from_meta.start_s, [3.0, 7.0]) and "(records)" in from_meta.source
    from_scen = api.records_window_times({"scenario": "dtg-warmup"}, 2)
    assert np.allclose(from_scen.start_s, [2.7, 5.9]) and "scenario dtg-warmup" in \
        from_scen.source
    fallback = api.records_window_times({}, 2)
    assert "the paper's" in fallback.source
    assert Terms(drift_degree=2, harmonics=3).count == 9
