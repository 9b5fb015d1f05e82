# SPDX-License-Identifier: Apache-2.0
"""Allan characterisation of every shipped scenario: `nsfpga record` + `nsfpga allan`.

For each scenario, static recordings on the simulated instrument (the turntable held,
windows back to back), each with its own gyro seed, go through the Allan fit; the fitted
ARW, bias instability and RRW are compared with the scenario's truth. A term the scenario
does not have must come out null (with an upper bound), a term it has must be recovered:
ARW within 10 %, bias instability within 25 % (issue "The real instrument in simulation").

The record plan per scenario (window, duration) is the one an engineer would choose for
that gyro: windows short enough that white noise dominates the shortest tau, a record long
enough to show the flicker floor (for the nav-grade FOG the floor starts near an hour of
tau). The dynamically tuned gyro's recording starts at power-on: its warm-up stays in the
record, as it would on the bench.

    .venv/bin/python bench/record_allan.py [--seeds 5] [--scenarios a,b] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "host"))

from nsfpga import api  # noqa: E402
from nsfpga.options import RecordPlan  # noqa: E402
from nsfpga.sim.scenario import load_scenario  # noqa: E402

# scenario: (window_s, duration_s)
# (each at most 14000 windows: two minutes of simulation at 100-130 windows/s)
PLANS: dict[str, tuple[float, float]] = {
    "paper": (0.5, 2000.0),
    "rough-turntable": (0.5, 2000.0),
    "tactical-fog": (2.0, 12000.0),  # floor from ~100 s, RRW above a few hours
    "dtg-warmup": (0.05, 350.0),  # flicker above white from 0.15 s: short windows
    "nav-fog": (20.0, 280000.0),  # white meets the floor near an hour: 78 h of record
    "rrw-demo": (5.0, 35000.0),  # written below: random walk above white from ~200 s
}
# No shipped scenario shows its rate random walk in a record this short (the flicker floor
# or the drift hides it for tens of hours), so the bench adds one whose walk does: its
# truth is then recovered like the others' ARW and BI.
EXTRA = {
    "rrw-demo": ('description = "white noise and a strong rate random walk (bench only)"\n'
                 "[gyro]\narw_deg_rt_h = 0.01\nbias_instability_deg_h = 0.0\n"
                 "rrw_deg_h_rt_h = 0.3\nseed = 105\n"),
}
TERMS = (("arw_deg_rt_h", "arw_deg_rt_h", 0.10),
         ("bias_instability_deg_h", "bias_instability_deg_h", 0.25),
         ("rrw_deg_h_rt_h", "rrw_deg_h_rt_h", None))  # no limit in the issue: shown, not judged


def one(name: str, seed: int, window_s: float, duration_s: float, save: Path
        ) -> dict:
    t0 = time.monotonic()
    sim = api.record_sim_options(window_s, scenario=name, seed=seed)
    with api.Instrument.open(sim=sim) as inst:
        rec = inst.record(RecordPlan(duration_s=duration_s, window_s=window_s), save=save,
                          progress=lambda _m: None)
    if not rec.ok:
        raise SystemExit(f"{name} seed {seed}: recording not usable: {rec.reason}")
    rep = api.allan_deviation(rec.records_file).report
    return {"seed": seed, "wall_s": time.monotonic() - t0, "windows": rec.windows,
            **{k: rep.get(k) for k, _t, _l in TERMS},
            **{f"{k}_uncertainty": rep.get(f"{k}_uncertainty") for k, _t, _l in TERMS},
            **{f"{k}_upper_bound": rep.get(f"{k}_upper_bound") for k, _t, _l in TERMS}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5, help="recordings per scenario")
    ap.add_argument("--scale", type=float, default=1.0,
                    help="record durations times this (a quick look: 0.2)")
    ap.add_argument("--scenarios", default=",".join(PLANS),
                    help="comma-separated shipped names (default: all)")
    ap.add_argument("--json", type=Path, help="write the figures and every recording here")
    args = ap.parse_args()
    names = [s for s in args.scenarios.split(",") if s]
    for n in names:
        if n not in PLANS:
            ap.error(f"--scenarios: no record plan for {n!r} (known: {', '.join(PLANS)})")
    out: dict = {"seeds": args.seeds, "scenarios": {}}
    print("Allan characterisation: nsfpga record + nsfpga allan on the simulated instrument, "
          f"{args.seeds} recordings per scenario\n  reproduce: .venv/bin/python "
          f"bench/record_allan.py --seeds {args.seeds}\n  error: fitted / truth - 1; "
          "'null' a term the fit reports absent (upper bound); limits ARW 10 %, BI 25 %\n")
    head = (f"{'scenario':<16}{'window':>7}{'record':>9}  {'term':<8}{'truth':>10}"
            f"{'mean fit':>11}{'errors %':>28}{'unc %':>7}  {'wall s':>7}")
    print(head)
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            window_s, duration_s = PLANS[name][0], PLANS[name][1] * args.scale
            spec = name
            if name in EXTRA:
                spec = str(Path(tmp) / f"{name}.toml")
                Path(spec).write_text(EXTRA[name])
            g = load_scenario(spec).gyro
            base = g.seed
            rows = []
            for i in range(args.seeds):
                seed = base + 1000 * (i + 1)
                print(f"  {name} seed {seed} ...", file=sys.stderr, flush=True)
                rows.append(one(spec, seed, window_s, duration_s, Path(tmp)))
            summ = {}
            wall = f"{np.median([r['wall_s'] for r in rows]):.0f}"
            for key, truth_key, limit in TERMS:
                truth = float(getattr(g, truth_key))
                vals = [r[key] for r in rows]
                fitted = [v for v in vals if v is not None]
                errs = [v / truth - 1.0 for v in fitted] if truth > 0 else []
                uncs = [r[f"{key}_uncertainty"] / r[key] for r in rows if r[key]]
                ok = (all(v is not None for v in vals) and
                      all(abs(e) <= limit for e in errs)) if truth > 0 and limit else \
                     (truth == 0 and not fitted) if limit else None
                summ[key] = {"truth": truth, "fitted": vals, "errors": errs,
                             "within_limit": ok, "limit": limit}
                short = key.split("_deg")[0].replace("bias_instability", "bi")
                mean = f"{np.mean(fitted):.3g}" if fitted else "null"
                errtxt = " ".join(f"{100 * e:+.0f}" for e in errs) if errs else \
                    ("all null" if not fitted else f"{len(fitted)} fitted")
                if len(fitted) < len(vals) and errs:
                    errtxt += f" ({len(vals) - len(fitted)} null)"
                unc = f"{100 * np.mean(uncs):.0f}" if uncs else "-"
                mark = "" if ok is None else ("  ok" if ok else "  FAIL")
                print(f"{name if key == TERMS[0][0] else '':<16}"
                      f"{(f'{window_s:g} s') if key == TERMS[0][0] else '':>7}"
                      f"{(f'{duration_s:g} s') if key == TERMS[0][0] else '':>9}  "
                      f"{short:<8}{truth:>10.3g}{mean:>11}{errtxt:>28}{unc:>7}  "
                      f"{wall if key == TERMS[0][0] else '':>7}{mark}")
            out["scenarios"][name] = {"window_s": window_s, "duration_s": duration_s,
                                      "terms": summ, "recordings": rows}
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
