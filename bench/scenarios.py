# SPDX-License-Identifier: Apache-2.0
"""The paper plan with plain LS on every shipped scenario: the baseline of issue 12.

For each shipped scenario (``nsfpga scenarios``), N seeks of the paper plan (90 positions,
the scenario's own timing in the plant's instrument-time map) on the simulated instrument,
fitted by plain least squares (``nsfpga seek --method ls``). Each seek starts a simulator of
its own with the scenario and two overrides, ``SimOptions(scenario=NAME, seed=S,
heading_deg=H)`` (``--sim-seed S --sim-heading H``): S replaces the scenario's [gyro] seed
(every random stream of the plant derives from it), H its [site] heading; every other term
is the scenario's. S and H come from ``numpy.random.default_rng((--seed, the scenario's
own seed))``, H uniform in [0, 360), so each scenario has its own streams and a run is
reproducible (the JSON lists every seek's S and H).

Per scenario: RMS of the heading error (wrapped to +-180 deg), its mean (the bias, with its
standard error), the mean of the seeks' reported 1-sigma, the white-noise Cramer-Rao bound
of the scenario (below), RMS / bound, and the median and largest wall time of a seek
(simulator start to stop; issue 12 wants <= 30 s).

The bound counts only the scenario's white noise: a window mean of window_s seconds has
sigma_w = ARW x 60 / sqrt(window_s) deg/h (ARW in deg/sqrt(h)), the curve's amplitude is
A = Omega cos(latitude) (both times the scale factor, which cancels), and n evenly spaced
positions give sigma_psi = sigma_w / (A sqrt(n / 2)) rad (the paper's eq. 12,
nsfpga.estimation.ls.crb_arcsec, which the bench checks it against). Anything else a
scenario has (flicker, random walk, drift, warm-up, tilt, eccentricity) is what an
estimator or a plan could still remove or average: the baseline the next issue must beat.

    .venv/bin/python bench/scenarios.py [--seeks 50] [--scenarios paper,nav-fog] [--seed 0]
                                        [--json FILE]
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "host"))  # this tree's host package, whatever is installed

from nsfpga.api import Instrument, SeekPlan, SimOptions, list_scenarios  # noqa: E402
from nsfpga.errors import NsfpgaError  # noqa: E402
from nsfpga.estimation.ls import ARCSEC_PER_RAD, crb_arcsec  # noqa: E402
from nsfpga.sim.instrument import SimProfile, build_simulator  # noqa: E402
from nsfpga.sim.scenario import EARTH_RATE_DEG_H, Scenario, load_scenario  # noqa: E402

POSITIONS = 90  # the paper plan
WALL_LIMIT_S = 30.0  # issue 12: a simulated 90-position seek


def say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def white_bound_arcsec(world: Scenario, n: int = POSITIONS) -> float:
    """The heading's Cramer-Rao bound from the scenario's white noise alone, arcsec:
    sigma_w / (A sqrt(n / 2)), sigma_w the ARW's noise on one window mean, A the Earth
    rate's horizontal component; both in deg/h (the scale factor cancels)."""
    sigma_w = world.gyro.arw_deg_rt_h * 60.0 / math.sqrt(world.turntable.window_s)
    amplitude = EARTH_RATE_DEG_H * math.cos(math.radians(world.site.latitude_deg))
    return sigma_w / (amplitude * math.sqrt(n / 2.0)) * ARCSEC_PER_RAD


def geometric_arcsec(world: Scenario) -> float:
    """The part of the LS heading error the table's geometry fixes (docs/scenarios.md):
    the axis tilt's turn of the curve at this heading plus the encoder zero's offset
    epsilon sin(delta) from the eccentricity."""
    ecc = world.encoder.eccentricity_arcsec * math.sin(
        math.radians(world.encoder.eccentricity_dir_deg))
    return world.tilt_heading_error_arcsec + ecc


def wrap_arcsec(got_deg: float, truth_deg: float) -> float:
    return ((got_deg - truth_deg + 180.0) % 360.0 - 180.0) * 3600.0


def one_seek(name: str, seed: int, heading: float, save: Path) -> dict[str, Any]:
    """One seek of the paper plan; its figures, or the reason it failed."""
    opts = SimOptions(scenario=name, seed=seed, heading_deg=heading)
    out: dict[str, Any] = {"seed": seed, "heading_deg": heading,
                           "geometric_arcsec": geometric_arcsec(opts.world())}
    t0 = time.monotonic()
    try:
        with Instrument.open(sim=opts) as inst:
            t1 = time.monotonic()
            res = inst.seek(SeekPlan(positions=POSITIONS), method="ls", save=save)
            t2 = time.monotonic()
    except NsfpgaError as exc:
        out["failed"] = f"{type(exc).__name__}: {exc}"
        return out
    out["wall_s"] = time.monotonic() - t0  # start, seek and fit, stop
    out["seek_s"] = t2 - t1
    if not res.complete or res.report is None:
        out["failed"] = f"incomplete: {res.reason}"
        return out
    out["measured_deg"] = res.report["heading_deg"]
    out["error_arcsec"] = wrap_arcsec(res.report["heading_deg"], heading)
    out["sigma_arcsec"] = res.report["sigma_arcsec"]
    out["positions"] = res.report["positions"]
    Path(res.records_file).unlink(missing_ok=True)
    return out


def draws(world: Scenario, seed: int, seeks: int) -> list[tuple[int, float]]:
    """(gyro seed, true heading) of each seek; the first k are the same for any N >= k."""
    rng = np.random.default_rng((seed, world.gyro.seed))
    out = []
    for _ in range(seeks):
        heading = float(rng.uniform(0.0, 360.0))
        out.append((int(rng.integers(0, 2**63)), heading))
    return out


def summarise(world: Scenario, runs: list[dict[str, Any]]) -> dict[str, Any]:
    ok = [r for r in runs if "failed" not in r]
    bound = white_bound_arcsec(world)
    code = crb_arcsec(POSITIONS, world.noise_mv * 1e-3, world.amplitude_v)
    fig: dict[str, Any] = {
        "scenario": world.name, "description": world.description, "seeks": len(runs),
        "completed": len(ok), "failed": [r["failed"] for r in runs if "failed" in r],
        "positions": POSITIONS, "window_noise_mv": world.noise_mv,
        "amplitude_v": world.amplitude_v, "white_bound_arcsec": bound,
        "crb_arcsec_code": code,
    }
    if not ok:
        return fig
    err = np.array([r["error_arcsec"] for r in ok])
    geo = np.array([r["geometric_arcsec"] for r in ok])
    wall = [r["wall_s"] for r in ok]
    rms = float(math.sqrt(np.mean(err**2)))
    fig.update({
        "rms_arcsec": rms,
        "mean_arcsec": float(err.mean()),
        "mean_stderr_arcsec": float(err.std(ddof=1) / math.sqrt(err.size)) if err.size > 1
        else math.nan,
        "std_arcsec": float(err.std(ddof=1)) if err.size > 1 else math.nan,
        "max_abs_arcsec": float(np.abs(err).max()),
        "mean_sigma_arcsec": float(np.mean([r["sigma_arcsec"] for r in ok])),
        "rms_over_bound": rms / bound,
        "rms_geometric_arcsec": float(math.sqrt(np.mean(geo**2))),
        "rms_less_geometric_arcsec": float(math.sqrt(np.mean((err - geo) ** 2))),
        "median_wall_s": statistics.median(wall),
        "max_wall_s": max(wall),
        "median_seek_s": statistics.median(r["seek_s"] for r in ok),
    })
    return fig


def commit() -> str:
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], cwd=ROOT,
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def command_line(args: argparse.Namespace) -> str:
    parts = [".venv/bin/python bench/scenarios.py", f"--seeks {args.seeks}",
             f"--seed {args.seed}"]
    if args.scenarios:
        parts.append(f"--scenarios {args.scenarios}")
    return " ".join(parts)


def format_table(doc: dict[str, Any]) -> str:
    lines = [
        f"Baseline: the paper plan ({POSITIONS} positions, plain LS) on the simulated "
        f"instrument, {doc['seeks']} seeks per scenario,",
        "  each with its own gyro seed and a random true heading",
        f"  reproduce: {doc['command']}",
        f"  ({doc['date']}, commit {doc['commit']})",
        "  error: LS heading - truth, wrapped to +-180 deg; sigma: the seek's reported "
        "1-sigma;",
        "  bound: the white-noise Cramer-Rao bound sqrt(2/n) sigma_w / A; wall: one seek, "
        "simulator start to stop;",
        f"  an RMS of {doc['seeks']} seeks is known to +-{100 / math.sqrt(2 * doc['seeks']):.0f} "
        "% (1 sigma), a mean to its standard error (s.e.)",
        "",
        f"{'scenario':16s} {'seeks':>5s} {'RMS':>9s} {'mean +- s.e.':>17s} "
        f"{'mean sigma':>10s} {'bound':>9s} {'RMS/bound':>9s} {'wall med':>8s} "
        f"{'wall max':>8s}",
        f"{'':16s} {'':5s} {'arcsec':>9s} {'arcsec':>17s} {'arcsec':>10s} {'arcsec':>9s} "
        f"{'':9s} {'s':>8s} {'s':>8s}",
    ]
    notes = []
    for f in doc["scenarios"]:
        done = f"{f['completed']}" if not f["failed"] else f"{f['completed']}/{f['seeks']}"
        if "rms_arcsec" not in f:
            lines.append(f"{f['scenario']:16s} {done:>5s}   (no seek completed)")
            continue
        mean = f"{f['mean_arcsec']:+.1f}"
        if math.isfinite(f["mean_stderr_arcsec"]):
            mean += f" +- {f['mean_stderr_arcsec']:.1f}"
        lines.append(
            f"{f['scenario']:16s} {done:>5s} {f['rms_arcsec']:9.1f} {mean:>17s} "
            f"{f['mean_sigma_arcsec']:10.1f} {f['white_bound_arcsec']:9.1f} "
            f"{f['rms_over_bound']:9.2f} {f['median_wall_s']:8.2f} {f['max_wall_s']:8.2f}")
        if f["rms_geometric_arcsec"] > 0.0:
            notes.append(
                f"  {f['scenario']}: tilt and eccentricity alone give "
                f"{f['rms_geometric_arcsec']:.1f}\" RMS at these headings; the error less "
                f"them has RMS {f['rms_less_geometric_arcsec']:.1f}\"")
        if f["max_wall_s"] > WALL_LIMIT_S:
            notes.append(f"  {f['scenario']}: a seek took {f['max_wall_s']:.1f} s, over the "
                         f"{WALL_LIMIT_S:.0f} s limit")
        for why in f["failed"]:
            notes.append(f"  {f['scenario']}: failed: {why}")
    return "\n".join(lines + ([""] + notes if notes else []))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=50, help="seeks per scenario (default 50)")
    ap.add_argument("--scenarios", default="",
                    help="comma-separated shipped names or .toml files (default: every "
                    "shipped scenario)")
    ap.add_argument("--seed", type=int, default=0,
                    help="seed of the seeks' gyro seeds and headings (default 0)")
    ap.add_argument("--json", type=Path, metavar="FILE", help="write the figures here")
    args = ap.parse_args()
    if args.seeks < 1:
        ap.error("--seeks must be at least 1")
    if args.seed < 0:
        ap.error("--seed must be >= 0")
    names = ([s.strip() for s in args.scenarios.split(",") if s.strip()] if args.scenarios
             else [s.name for s in list_scenarios()])
    try:
        worlds = [load_scenario(n) for n in names]
    except NsfpgaError as exc:
        ap.error(str(exc))
    for world in worlds:  # the bound written out here against the code's eq. 12 in volts
        bound = white_bound_arcsec(world)
        code = crb_arcsec(POSITIONS, world.noise_mv * 1e-3, world.amplitude_v)
        if not math.isclose(bound, code, rel_tol=1e-9):
            sys.exit(f"{world.name}: white bound {bound}\" but crb_arcsec gives {code}\"")
    t_start = time.monotonic()
    build_simulator(SimProfile(), progress=say)  # once; every seek reuses the binary
    doc: dict[str, Any] = {
        "what": f"paper plan ({POSITIONS} positions), plain LS, on the simulated instrument",
        "command": command_line(args), "commit": commit(),
        "date": datetime.date.today().isoformat(), "seeks": args.seeks, "seed": args.seed,
        "scenarios": [],
    }
    with tempfile.TemporaryDirectory() as tmp:
        for world, name in zip(worlds, names, strict=True):
            runs = []
            for k, (seed, heading) in enumerate(draws(world, args.seed, args.seeks)):
                r = one_seek(name, seed, heading, Path(tmp))
                runs.append(r)
                if "failed" in r:
                    say(f"{world.name:16s} {k + 1:3d}/{args.seeks} seed {seed} heading "
                        f"{heading:.4f}: FAILED {r['failed']}")
                else:
                    say(f"{world.name:16s} {k + 1:3d}/{args.seeks} heading {heading:8.4f} "
                        f"error {r['error_arcsec']:+9.1f}\" sigma {r['sigma_arcsec']:8.1f}\" "
                        f"{r['wall_s']:5.2f} s")
            fig = summarise(world, runs)
            fig["runs"] = runs
            doc["scenarios"].append(fig)
    doc["total_s"] = time.monotonic() - t_start
    table = format_table(doc)
    print(table)
    print(f"\n({doc['total_s']:.0f} s in all)")
    if args.json:
        args.json.write_text(json.dumps(doc, indent=1) + "\n")
        say(f"figures written to {args.json}")
    return 0 if all(f["completed"] == f["seeks"] for f in doc["scenarios"]) else 1


if __name__ == "__main__":
    sys.exit(main())
