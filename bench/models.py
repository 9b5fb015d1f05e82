# SPDX-License-Identifier: Apache-2.0
"""Monte-Carlo of the least-squares models on the simulated instrument.

For each scenario, N seeks (90 positions, the scenario's heading, seeds first-seed..+N, a
fresh simulated instrument each, so every seek starts at power-on) through nsfpga.api;
every model (ls, drift, harmonic, gls, auto) fits each seek's records. Per scenario and
model: the RMS and mean heading error against the simulated truth, the mean reported sigma,
and the z-scores' (error / sigma) standard deviation and RMS. The issue's criterion: the
z-scores' standard deviation within [0.85, 1.2] for every model on the scenario it fits
(rows marked *). gls and auto take the scenario's [gyro] as their gyro description.

Scenarios: the shipped ones by name, and ``paper-warmup``, written here: the paper's gyro
with dtg-warmup's drift and warm-up and nothing else (the scenario a drift model fits;
dtg-warmup's flicker is a noise no polynomial takes).

    .venv/bin/python bench/models.py --seeks 40 [--json] [--check] [--scenarios paper ...]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "host"))

from nsfpga import api  # noqa: E402
from nsfpga.estimation.ls import wrap_deg_diff  # noqa: E402
from nsfpga.options import ModelOptions, SeekPlan, SimOptions  # noqa: E402

MODELS = ("ls", "drift", "harmonic", "gls", "auto")
SCENARIOS = ("paper", "paper-warmup", "dtg-warmup", "rough-turntable", "tactical-fog",
             "nav-fog")
FITS = {  # the scenario each model is meant for
    "ls": ("paper",),
    "drift": ("paper-warmup",),
    "harmonic": ("rough-turntable",),
    "gls": ("dtg-warmup", "tactical-fog", "nav-fog"),
    "auto": ("paper", "paper-warmup", "dtg-warmup"),
}
PAPER_WARMUP = """\
description = "the paper's gyro with dtg-warmup's drift and warm-up, nothing else"
[gyro]
drift_deg_h_per_h = 0.05
warmup_deg_h = 0.3
warmup_tau_s = 600.0
seed = 105
"""
Z_RANGE = (0.85, 1.2)


def scenario_spec(name: str, folder: Path) -> str:
    if name == "paper-warmup":
        path = folder / "paper-warmup.toml"
        path.write_text(PAPER_WARMUP)
        return str(path)
    return name


def known_offset_arcsec(world: api.Scenario) -> float:
    """The heading's constant offsets no model of the curve removes: the axis tilt's turn
    and the encoder zero's eccentricity error epsilon sin(delta) (docs/scenarios.md)."""
    e = world.encoder
    return world.tilt_heading_error_arcsec + e.eccentricity_arcsec * math.sin(
        math.radians(e.eccentricity_dir_deg))


def run_scenario(name: str, seeks: int, first_seed: int, positions: int, folder: Path,
                 say: Any, keep: Path | None = None) -> dict[str, Any]:
    spec = scenario_spec(name, folder)
    world = api.load_scenario(spec)
    truth = world.site.heading_deg % 360.0
    per: dict[str, dict[str, list[float]]] = {m: {"err": [], "sigma": []} for m in MODELS}
    chosen: dict[str, int] = {}
    wall = []
    for i in range(seeks):
        seed = first_seed + i
        t0 = time.monotonic()
        with api.Instrument.open(sim=SimOptions(scenario=spec, seed=seed)) as inst:
            res = inst.seek(SeekPlan(positions=positions), save=keep / name if keep else folder)
        wall.append(time.monotonic() - t0)
        if not res.complete:
            raise RuntimeError(f"{name} seed {seed}: {res.reason}")
        recs = api.load_records(res.records_file)
        for m in MODELS:
            opts = ModelOptions(model=m, gyro_model=world if m in ("gls", "auto") else None)
            rep = api.fit_records(recs, model=opts).report
            per[m]["err"].append(wrap_deg_diff(rep["heading_deg"], truth) * 3600.0)
            per[m]["sigma"].append(rep["sigma_arcsec"])
            if m == "auto":
                label = rep["model_choice"]["chosen_label"]
                chosen[label] = chosen.get(label, 0) + 1
        if not keep:
            res.records_file.unlink()
        say(f"{name}: seek {i + 1}/{seeks} ({wall[-1]:.1f} s)  "
            + "  ".join(f"{m} {per[m]['err'][-1]:+.0f}\"" for m in MODELS))
    offset = known_offset_arcsec(world)
    rows = []
    for m in MODELS:
        err = np.array(per[m]["err"])
        sig = np.array(per[m]["sigma"])
        z = err / sig
        zc = (err - offset) / sig
        rows.append({
            "scenario": name, "model": m, "fits": name in FITS[m], "seeks": seeks,
            "rms_error_arcsec": float(np.sqrt(np.mean(err ** 2))),
            "mean_error_arcsec": float(np.mean(err)),
            "mean_sigma_arcsec": float(np.mean(sig)),
            "z_std": float(np.std(z, ddof=1)) if seeks > 1 else math.nan,
            "z_rms": float(np.sqrt(np.mean(z ** 2))),
            "z_rms_less_offset": float(np.sqrt(np.mean(zc ** 2))),
            "known_offset_arcsec": offset,
            "z_in_range": bool(Z_RANGE[0] <= np.std(z, ddof=1) <= Z_RANGE[1])
            if seeks > 1 else None,
        })
    return {"scenario": name, "truth_heading_deg": truth, "rows": rows,
            "auto_chose": chosen, "mean_seek_wall_s": float(np.mean(wall))}


def format_table(results: list[dict[str, Any]]) -> str:
    out = [f"{'scenario':16s} {'model':9s} {'RMS err':>9s} {'mean err':>9s} "
           f"{'mean sigma':>10s} {'z std':>6s} {'z rms':>6s}  fits"]
    for res in results:
        for r in res["rows"]:
            mark = "*" if r["fits"] else " "
            ok = ("ok" if r["z_in_range"] else "OUT") if r["fits"] else ""
            out.append(f"{r['scenario']:16s} {r['model']:9s} {r['rms_error_arcsec']:8.1f}\" "
                       f"{r['mean_error_arcsec']:+8.1f}\" {r['mean_sigma_arcsec']:9.1f}\" "
                       f"{r['z_std']:6.2f} {r['z_rms']:6.2f}  {mark} {ok}")
        if res["auto_chose"]:
            picks = ", ".join(f"{k} x{v}" for k, v in sorted(res["auto_chose"].items()))
            out.append(f"{'':16s} auto chose: {picks}")
        off = res["rows"][0]["known_offset_arcsec"]
        if off:
            out.append(f"{'':16s} known constant offset (tilt + encoder zero): {off:+.1f}\"")
    out.append(f"* the scenario the model fits; z std must be within [{Z_RANGE[0]}, "
               f"{Z_RANGE[1]}]")
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=100, help="seeks per scenario (default 100)")
    ap.add_argument("--scenarios", nargs="+", default=list(SCENARIOS),
                    help=f"scenarios (default: {' '.join(SCENARIOS)})")
    ap.add_argument("--positions", type=int, default=90)
    ap.add_argument("--first-seed", type=int, default=5000)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--keep", type=Path, default=None, metavar="DIR",
                    help="keep the records in DIR/<scenario>/ (default: deleted)")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 when a model's z std on its scenario is outside the range")
    args = ap.parse_args()

    def say(msg: str) -> None:
        if not args.quiet:
            print(msg, file=sys.stderr, flush=True)

    t0 = time.monotonic()
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.scenarios:
            results.append(run_scenario(name, args.seeks, args.first_seed, args.positions,
                                        Path(tmp), say, args.keep))
    summary = {"seeks": args.seeks, "positions": args.positions, "results": results,
               "wall_s": time.monotonic() - t0}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"Models on the simulated instrument: {args.seeks} seeks x {args.positions} "
              f"positions per scenario ({summary['wall_s']:.0f} s)")
        print(format_table(results))
    fits = [r for res in results for r in res["rows"] if r["fits"]]
    return 1 if args.check and not all(r["z_in_range"] for r in fits) else 0


if __name__ == "__main__":
    sys.exit(main())
