# SPDX-License-Identifier: Apache-2.0
"""bench/scenarios.py runs: two seeks of the paper scenario, its JSON has the figures."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_bench_scenarios_two_paper_seeks(tmp_path: Path) -> None:
    out = tmp_path / "figures.json"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "scenarios.py"), "--seeks", "2",
         "--scenarios", "paper", "--json", str(out)],
        capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Baseline: the paper plan" in proc.stdout
    doc = json.loads(out.read_text())
    assert {"command", "commit", "date", "seeks", "seed", "scenarios"} <= doc.keys()
    (fig,) = doc["scenarios"]
    assert fig["scenario"] == "paper" and fig["completed"] == fig["seeks"] == 2
    for key in ("rms_arcsec", "mean_arcsec", "mean_sigma_arcsec", "white_bound_arcsec",
                "rms_over_bound", "median_wall_s", "max_wall_s"):
        assert math.isfinite(fig[key]), key
    assert fig["rms_arcsec"] > 0.0
    # the paper's white bound, eq. 12 written out: sqrt(2 / 90) 2.1 mV / 3.23 V rad
    assert math.isclose(fig["white_bound_arcsec"],
                        math.degrees(math.sqrt(2 / 90) * 2.1e-3 / 3.23) * 3600, rel_tol=1e-9)
    assert [len(fig["runs"]), fig["runs"][0]["positions"]] == [2, 90]
    assert fig["runs"][0]["seed"] != fig["runs"][1]["seed"]
