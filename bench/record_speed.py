# SPDX-License-Identifier: Apache-2.0
"""Speed of a static recording on the simulated instrument.

Prints, for simulated windows of several lengths in clocks (SPI samples of 256 clocks), the
wall time per window, the windows per second and the windows the core dropped because the
host did not read the records in time (the shortest window without drops is the host's
read-out over the simulator's UART: 950 bits at 8 clocks a bit, plus its latency); then the
wall time of whole ``nsfpga record`` runs of --duration instrument seconds with windows of
0.5 s and 1 s (the windows ``nsfpga record`` gives the simulated instrument,
nsfpga.api.RECORD_SIM_WINDOW_CLKS long whatever window_s is).

    .venv/bin/python bench/record_speed.py [--duration 4000] [--quick]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from nsfpga import api
from nsfpga.options import RecordPlan, SimOptions

ROOT = Path(__file__).resolve().parents[1]


def sweep(samples: int, windows: int, save: Path) -> tuple[float, int, int]:
    """(wall s, windows received, windows dropped) of one recording of windows of this many
    SPI samples (0.5 s each), the host's own check of the window length switched off."""
    margin, api.RECORD_LINK_MARGIN = api.RECORD_LINK_MARGIN, 0.0
    try:
        with api.Instrument.open(sim=SimOptions(window_s=0.5, window_samples=samples)) as inst:
            r = inst.record(RecordPlan(duration_s=windows * 0.5), save=save)
    finally:
        api.RECORD_LINK_MARGIN = margin
    return r.wall_s, r.windows, r.dropped


def record_cli(duration_s: float, window_s: float, save: Path) -> dict:
    cmd = [sys.executable, "-m", "nsfpga.cli", "record", "--json", "--quiet", "--save",
           str(save), "--duration", repr(duration_s), "--window-s", repr(window_s)]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=3600)
    if proc.returncode != 0:
        raise SystemExit(f"record failed: {proc.stderr.strip()[-500:]}")
    out = json.loads(proc.stdout)
    out["process_s"] = time.monotonic() - t0
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=4000.0,
                    help="instrument seconds of the whole recordings (default: %(default)g)")
    ap.add_argument("--windows", type=int, default=300, help="windows per sweep point")
    ap.add_argument("--quick", action="store_true",
                    help="a tenth of the duration and fewer sweep points")
    args = ap.parse_args()
    duration = args.duration / 10 if args.quick else args.duration
    points = (24, 40, 48) if args.quick else (16, 24, 32, 36, 40, 44, 48, 64)
    with tempfile.TemporaryDirectory() as tmp:
        save = Path(tmp)
        print("window (SPI samples, clocks)  wall per window  windows/s  dropped")
        shortest = None
        for m in points:
            wall, got, dropped = sweep(m, args.windows, save)
            print(f"{m:4d} samples {m * 256:7d} clocks  {wall / max(got, 1) * 1e3:8.2f} ms  "
                  f"{got / wall:9.1f}  {dropped:4d} of {args.windows}")
            if dropped == 0 and shortest is None:
                shortest = m
        if shortest is not None:
            print(f"shortest window without drops: {shortest} samples ({shortest * 256} "
                  "clocks) of any window_s (the simulator maps window_s onto them)")
        default = api.RECORD_SIM_WINDOW_CLKS
        print(f"nsfpga record's simulated window: {default} clocks")
        for window_s in (0.5, 1.0):
            r = record_cli(duration, window_s, save)
            print(f"record of {duration:g} s with windows of {window_s:g} s: {r['windows']} "
                  f"windows, {r['dropped']} dropped, {r['wall_s']:.1f} s wall recording "
                  f"({r['windows_per_s']:.1f} windows/s), {r['process_s']:.1f} s the whole "
                  "command")
    return 0


if __name__ == "__main__":
    sys.exit(main())
