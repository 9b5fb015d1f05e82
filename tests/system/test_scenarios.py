# SPDX-License-Identifier: Apache-2.0
"""System tests of the scenarios: the paper scenario is today's world bit for bit, every
shipped scenario seeks, and each error term of the plant reaches the records, at the
instrument time the scenario gives it (docs/scenarios.md).

The term tests switch one term on at a time (drift with warm-up, flicker with random walk) in
a world without white noise (the paper scenario with ARW 0), so a record differs from the
ideal R + A cos(theta - psi) at the table's true resting angle (the plant's stop log) by
the term alone, and the ADC's rounding (half an LSB, 0.6 uV, of a window mean).
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest

from nsfpga.api import Instrument, SeekPlan
from nsfpga.estimation.ls import fit_ls
from nsfpga.sim.instrument import SimProfile, SimulatedInstrument
from nsfpga.sim.scenario import EARTH_RATE_DEG_H, Scenario, list_scenarios, paper

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
NSFPGA = [sys.executable, "-m", "nsfpga.cli"]
COLUMNS = ("index", "encoder", "n", "sum_y", "sum_y2", "flags", "spread", "y_min", "y_max",
           "saturated", "out_of_range", "tstamp")
POSITIONS = 24
PERIOD_S = (3.2, 3.27)  # a position in instrument time: index 0.2 + settle 2.5 + window 0.5 +
# the wait for the next ADC sample and the record's hand-over (a few ADC periods at most)


def rows(path: str | Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


# ------------------------------------------------------------------------ bit for bit

REFERENCES = [
    ("paper_seed1_90.csv", ["--sim-seed", "1"]),
    ("paper_seed5_37_h359.99.csv", ["--sim-seed", "5", "--positions", "37",
                                    "--sim-heading", "359.99"]),
]


@pytest.mark.parametrize("scenario", [None, "paper"], ids=["plain", "scenario-paper"])
@pytest.mark.parametrize(("reference", "args"), REFERENCES, ids=[r for r, _ in REFERENCES])
def test_paper_scenario_is_todays_world(tmp_path: Path, reference: str, args: list[str],
                                        scenario: str | None) -> None:
    extra = [] if scenario is None else ["--scenario", scenario]
    proc = subprocess.run([*NSFPGA, "seek", "--json", "--quiet", "--save", str(tmp_path),
                           *extra, *args], capture_output=True, text=True, timeout=300,
                          cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = json.loads(proc.stdout)
    assert report["scenario"] == "paper"
    got, want = rows(report["records_file"]), rows(DATA / reference)
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert {c: g[c] for c in COLUMNS} == {c: w[c] for c in COLUMNS}, g["index"]


@pytest.mark.parametrize("name", [s.name for s in list_scenarios() if s.name != "paper"])
def test_every_scenario_seeks(tmp_path: Path, name: str) -> None:
    proc = subprocess.run([*NSFPGA, "seek", "--json", "--quiet", "--save", str(tmp_path),
                           "--scenario", name, "--positions", str(POSITIONS)],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = json.loads(proc.stdout)
    assert report["complete"] and report["positions"] == POSITIONS
    assert report["scenario"] == name and report["flagged_positions"] == 0
    assert "# scenario=" + name in Path(report["records_file"]).read_text()
    assert math.isfinite(report["error_arcsec"])


# ------------------------------------------------------------------------ one term at a time

@dataclass
class Seek:
    volts: np.ndarray       # window means, V
    encoder: np.ndarray     # counts
    flags: list[int]
    true_counts: np.ndarray  # where the table rested at each position (the plant's truth)
    stops: list[tuple[float, ...]]  # S lines: stop, cycle, t_stop, stepper, true, reading
    heading_deg: float
    truth: dict

    @property
    def ideal(self) -> np.ndarray:
        """The window means of the world without the term: R + A cos(theta - psi) at the
        true resting angles (the quiet world has nothing else)."""
        theta = 2 * np.pi * self.true_counts / CPR
        return self.truth["bias_v"] + self.truth["amplitude_v"] * np.cos(
            theta - math.radians(self.truth["heading_deg"]))

    @property
    def ideal_heading_deg(self) -> float:
        """The LS heading of the ideal window means at the encoder's angles."""
        return fit_ls(2 * np.pi * self.encoder / CPR, self.ideal).heading_deg


def quiet(**parts: object) -> Scenario:
    """The paper scenario without white noise, with the sections' values changed."""
    base = paper()
    changed = {"gyro": replace(base.gyro, arw_deg_rt_h=0.0)}
    for section, values in parts.items():
        changed[section] = replace(changed.get(section, getattr(base, section)), **values)
    return replace(base, name="quiet", **changed)


def seek(world: Scenario, tmp: Path) -> Seek:
    with SimulatedInstrument.from_scenario(world, SimProfile(),
                                           extra_args=["--log-stops"]) as sim:
        truth = sim.truth
        with Instrument.open(sim.port) as inst:
            res = inst.seek(SeekPlan(positions=POSITIONS, timing="sim"), save=tmp)
            lsb = inst.info.lsb_v
    assert res.complete, res.reason
    stops = [tuple(float(v) for v in line.split()[1:]) for line in sim.stderr_text().splitlines()
             if line.startswith("S ")]
    assert len(stops) == POSITIONS - 1  # position 0 needs no move
    return Seek(volts=np.array([r.sum_y / r.n * lsb for r in res.records]),
                encoder=np.array([r.encoder for r in res.records]),
                flags=[r.flags for r in res.records],
                true_counts=np.array([0.0, *[s[4] for s in stops]]), stops=stops,
                heading_deg=res.heading_deg or math.nan, truth=truth)


def arcsec(a: float, b: float) -> float:
    return ((a - b + 180.0) % 360.0 - 180.0) * 3600.0


CPR = 460800
SCALE = paper().gyro.scale_v_per_deg_h
QUANT_V = 1.5 * 10.0 / 2**23  # a window mean's rounding (half an LSB), with room


def test_axis_tilt(tmp_path: Path) -> None:
    world = quiet(turntable={"axis_tilt_arcsec": 60.0, "axis_tilt_dir_deg": 100.0})
    got = seek(world, tmp_path)
    assert got.flags == [0] * POSITIONS
    # no index error: every stop rests where the stepper put it, and the encoder reads it
    assert all(s[4] == s[3] and s[5] == s[4] for s in got.stops)
    assert np.array_equal(got.encoder, np.floor(got.true_counts))
    theta = 2 * np.pi * got.true_counts / CPR
    c = SCALE * EARTH_RATE_DEG_H * math.sin(math.radians(45.0)) * math.radians(60.0 / 3600)
    assert np.allclose(got.volts - got.ideal, -c * np.cos(theta - math.radians(100.0)),
                       rtol=0, atol=QUANT_V)
    # the 1-theta term turns the fitted heading by about beta tan(lat) (here 60")
    expect = world.tilt_heading_error_arcsec
    assert 59.0 < expect < 60.0
    assert arcsec(got.heading_deg, got.ideal_heading_deg) == pytest.approx(expect, abs=0.2)


def test_encoder_eccentricity(tmp_path: Path) -> None:
    eps, delta = 300.0, 40.0
    got = seek(quiet(encoder={"eccentricity_arcsec": eps, "eccentricity_dir_deg": delta}),
               tmp_path)
    eps_counts = eps / 1296000 * CPR
    d = math.radians(delta)
    for s in got.stops:
        th = 2 * math.pi * s[4] / CPR
        assert s[5] - s[4] == pytest.approx(eps_counts * (math.sin(th - d) + math.sin(d)),
                                            abs=1e-9)
    # the records hold what the encoder reads, not where the table is (the gyro's angle)
    assert np.array_equal(got.encoder[1:], np.floor([s[5] for s in got.stops]) % CPR)
    assert not np.array_equal(got.encoder, np.floor(got.true_counts))
    assert np.allclose(got.volts, got.ideal, rtol=0, atol=QUANT_V)
    # the first harmonic of the reading error does not turn the fit; the index's offset
    # from the mean frame, eps sin(delta), does
    err = arcsec(got.heading_deg, got.truth["heading_deg"])
    assert err == pytest.approx(eps * math.sin(d), abs=2.0)


def test_index_error(tmp_path: Path) -> None:
    sigma = 20.0  # arcsec
    got = seek(quiet(turntable={"index_error_arcsec": sigma}), tmp_path)
    assert got.flags == [0] * POSITIONS  # the creep is over before the window
    slips = np.array([s[4] - s[3] for s in got.stops]) * 1296000 / CPR  # arcsec
    n = slips.size
    assert np.all(slips != 0)
    assert abs(slips.mean()) < 3.5 * sigma / math.sqrt(n)
    assert 0.6 * sigma < slips.std(ddof=1) < 1.45 * sigma  # chi, 22 dof: about +-3.5 sigma
    # the encoder sees the true resting place, and so does the gyro
    assert np.array_equal(got.encoder, np.floor(got.true_counts))
    assert np.allclose(got.volts, got.ideal, rtol=0, atol=QUANT_V)


def window_mean_ring(r: float, f: float, tau: float, settle_s: float, offset_s: float
                     ) -> float:
    """The ringing's mean over a window whose first sample is settle_s + offset_s after
    the stop (16 samples, 1/32 s apart: the simulator's window of 0.5 s)."""
    ts = settle_s + offset_s + np.arange(16) / 32.0
    return float(np.mean(r * np.exp(-ts / tau) * np.sin(2 * np.pi * f * ts)))


def test_ringing_after_each_stop(tmp_path: Path) -> None:
    ring = {"ring_deg_h": 2.0, "ring_hz": 0.5, "ring_tau_s": 1.5}
    settle = 1.0
    got = seek(quiet(turntable={**ring, "settle_s": settle}), tmp_path)
    diff = got.volts - got.ideal
    assert abs(diff[0]) < QUANT_V  # position 0 follows no stop
    # the window's first sample comes 6 to 40 ms after settle_s (the settle span ends a
    # sample period early; the core starts the window up to a sample period later)

    def bounds(settle_s: float) -> tuple[float, float]:
        vals = [window_mean_ring(*ring.values(), settle_s, off) * SCALE
                for off in np.linspace(0.0, 0.045, 10)]
        return min(vals) - QUANT_V, max(vals) + QUANT_V

    lo, hi = bounds(settle)
    assert np.all((diff[1:] > lo) & (diff[1:] < hi)), (diff, lo, hi)
    # the window means depend on the settling time: at the paper's 2.5 s they would be
    # another value
    lo2, hi2 = bounds(2.5)
    assert hi2 < lo or lo2 > hi


def test_drift_and_warmup_at_instrument_time(tmp_path: Path) -> None:
    d, w, tau = 3.6, 2.0, 30.0  # 0.001 deg/h per second; a warm-up decaying in 30 s
    got = seek(quiet(gyro={"drift_deg_h_per_h": d, "warmup_deg_h": w, "warmup_tau_s": tau}),
               tmp_path)
    rate = (got.volts - got.ideal) / SCALE  # deg/h
    k = np.arange(POSITIONS)

    def model(t0: float, period: float) -> np.ndarray:
        t = t0 + period * k + 0.25  # the window's middle
        return d * t / 3600.0 + w * np.exp(-t / tau)

    from scipy.optimize import least_squares

    fit = least_squares(lambda p: (model(*p) - rate) * 1e4, x0=[1.0, 3.0])
    t0, period = fit.x
    # the windows are one position's period apart in instrument time: index + settle +
    # window (+ the wait for the next ADC sample)
    assert PERIOD_S[0] < period < PERIOD_S[1], period
    # the first window: after the host's identification and configuration (the plant's
    # time runs at the window rate while the core is at rest) and the first settling
    assert 2.5 < t0 < 60.0, t0
    # each window starts 6 to 40 ms after its settle_s: 40 ms of the steepest slope
    assert np.max(np.abs(model(t0, period) - rate)) < 0.04 * (w / tau + d / 3600.0)


def test_flicker_and_random_walk_reach_the_records(tmp_path: Path) -> None:
    """Loose checks (24 positions, one realisation): the increments between positions
    have the size the processes give at the position period."""
    b, k = 0.5, 2.0
    got = seek(quiet(gyro={"bias_instability_deg_h": b, "rrw_deg_h_rt_h": k}), tmp_path)
    assert got.truth["rrw_deg_h_rt_h"] == k and got.truth["scenario"] == "quiet"
    rate = (got.volts - got.ideal) / SCALE
    avar1 = 0.5 * np.mean(np.diff(rate) ** 2)  # Allan variance at one position's period
    expect = (0.664 * b) ** 2 + k * k * (3.23 / 3600) / 3  # flicker floor + RRW at 3.23 s
    assert 0.3 < avar1 / expect < 3.0
    assert np.std(rate) > 0.1 * b
