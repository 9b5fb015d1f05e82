# SPDX-License-Identifier: Apache-2.0
"""System tests of the static recording: ``nsfpga record`` on the simulated instrument (the
paper scenario) writes windows back to back, and ``nsfpga allan`` on that file recovers the
scenario's angle random walk; bad input is one line of error.

The recording is 1500 windows of 0.5 s (750 s of instrument time, about 20 s of wall time):
the Allan fit's reported ARW uncertainty is then about 2.3 % (over many seeds 2.5 % on
average, 4.3 % at worst; 1000 windows would give 3.3 %), so a 10 % tolerance is more than
three of its sigmas.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from nsfpga.driver import regfields
from nsfpga.io.records import read_static
from nsfpga.sim.scenario import PAPER_ARW_DEG_RT_H, PAPER_SCALE_V_PER_DEG_H

ROOT = Path(__file__).resolve().parents[2]
NSFPGA = [sys.executable, "-m", "nsfpga.cli"]
WINDOWS = 1500
WINDOW_S = 0.5
FLAG_STATIC = regfields.bit("REC_0", "FLAG_STATIC")
FLAG_DROPPED = regfields.bit("REC_0", "FLAG_DROPPED")


def run_cli(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*NSFPGA, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> dict:
    folder = tmp_path_factory.mktemp("static")
    proc = run_cli("record", "--duration", str(WINDOWS * WINDOW_S), "--window-s",
                   str(WINDOW_S), "--json", "--save", str(folder))
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert "record: window" in proc.stderr  # progress on stderr
    return json.loads(proc.stdout)


def test_record_json(recording: dict) -> None:
    r = recording
    for key in ("records_file", "windows", "duration_s", "window_s", "window_samples",
                "dropped", "scenario", "complete", "wall_s"):
        assert key in r, key
    assert r["windows"] == r["windows_planned"] == WINDOWS and r["dropped"] == 0
    assert r["duration_s"] == WINDOWS * WINDOW_S and r["window_s"] == WINDOW_S
    assert r["scenario"] == "paper" and r["complete"] and r["source"] == "sim"
    assert r["scale_v_per_deg_h"] == PAPER_SCALE_V_PER_DEG_H
    assert r["truth_arw_deg_rt_h"] == pytest.approx(PAPER_ARW_DEG_RT_H, rel=1e-12)
    print(f"{r['windows']} windows in {r['wall_s']:.1f} s: {r['windows_per_s']:.0f} windows/s")


def test_windows_back_to_back(recording: dict) -> None:
    path = Path(recording["records_file"])
    assert path.name.startswith("record-") and path.parent.is_dir()
    rec = read_static(path)
    assert rec.meta["mode"] == "static" and rec.meta["status"] == "complete"
    assert float(rec.meta["window_s"]) == WINDOW_S
    assert rec.meta_float("scale_v_per_deg_h") == PAPER_SCALE_V_PER_DEG_H
    assert rec.gyro_v.size == WINDOWS and rec.gaps() == []
    assert rec.n is not None and rec.tstamp is not None and rec.flags is not None
    assert (rec.n == recording["window_samples"]).all()
    assert (np.diff(rec.tstamp) == rec.n[:-1]).all()  # every sample in exactly one window
    assert (rec.flags == FLAG_STATIC).all() and not (rec.flags & FLAG_DROPPED).any()
    # at rest the window means scatter with the paper's 2.1 mV about R + A cos(psi)
    assert np.std(rec.gyro_v, ddof=1) == pytest.approx(2.1e-3, rel=0.1)


def test_allan_recovers_the_arw(recording: dict) -> None:
    proc = run_cli("allan", recording["records_file"], "--json")
    assert proc.returncode == 0, proc.stderr[-3000:]
    a = json.loads(proc.stdout)
    arw, unc = a["arw_deg_rt_h"], a["arw_deg_rt_h_uncertainty"]
    print(f"ARW {arw:.4g} +- {unc:.2g} deg/sqrt(h), the scenario's {PAPER_ARW_DEG_RT_H:.4g}")
    assert unc / arw < 0.1 / 3
    assert arw == pytest.approx(PAPER_ARW_DEG_RT_H, rel=0.10)
    assert a["windows"] == WINDOWS and a["window_s"] == WINDOW_S


@pytest.mark.parametrize(("args", "flag"), [
    (["--duration", "-5"], "--duration"),
    (["--duration", "0"], "--duration"),
    (["--duration", "100", "--window-s", "0.001"], "--window-s"),
    (["--duration", "100", "--window-s", "4000"], "--window-s"),
    (["--duration", "1e6", "--window-s", "0.5"], "--duration"),      # 2e6 windows > 2^20
    (["--duration", "600000"], "--duration"),                        # 1.2e6 of the scenario's
], ids=["negative", "zero", "window-short", "window-long", "too-many", "too-many-default"])
def test_bad_input(tmp_path: Path, args: list[str], flag: str) -> None:
    proc = run_cli("record", "--save", str(tmp_path), *args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"nsfpga: error: {flag} "), proc.stderr
    assert not list(tmp_path.iterdir())


def test_recording_keeps_the_seeks_sums(tmp_path: Path) -> None:
    """A static recording's records go to the FIFO only: the accumulator keeps the sums and
    the on-chip heading of the seek before it (a seek after a recording: the sequencer's
    block test)."""
    from nsfpga.api import Instrument, RecordPlan, SeekPlan, record_sim_options

    with Instrument.open(sim=record_sim_options(seed=3)) as inst:
        first = inst.seek(SeekPlan(positions=4), save=tmp_path)
        assert first.complete and first.report is not None
        before = inst.device.accumulated()
        assert before.n == 4
        rec = inst.record(RecordPlan(duration_s=40.0), save=tmp_path)
        assert rec.ok and rec.windows == 80, rec.report
        after = inst.device.accumulated()
        assert after == before
        assert inst.device.status() & regfields.bit("STATUS", "HEADING_VALID")
