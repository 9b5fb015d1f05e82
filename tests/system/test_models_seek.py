# SPDX-License-Identifier: Apache-2.0
"""A short seek with `--model auto` on the dtg-warmup scenario: the model's keys in the
report, the chosen model and why, the records' instrument timing for `fit` again."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT / "host"), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "nsfpga.cli", *args], capture_output=True,
                          text=True, timeout=300, cwd=ROOT, env=env)


def test_seek_model_auto_dtg_warmup(tmp_path: Path) -> None:
    proc = run_cli("seek", "--positions", "24", "--model", "auto", "--scenario", "dtg-warmup",
                   "--json", "--quiet", "--save", str(tmp_path))
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout)
    for key in ("model", "model_terms", "heading_deg", "sigma_arcsec", "residual_std_v",
                "model_choice", "ls_heading_deg", "error_arcsec", "gyro_model", "time_axis"):
        assert key in out, key
    choice = out["model_choice"]
    assert choice["requested"] == "auto" and choice["chosen"] == out["model"] == "gls"
    assert "lowest BIC" in choice["why"]
    assert out["gyro_model"]["source"] == "scenario dtg-warmup"
    assert out["model_terms"][:3] == ["bias", "cos", "sin"]
    assert "2.5 s settle" in out["time_axis"] and "records" in out["time_axis"]
    assert out["sigma_arcsec"] > 100.0  # the flicker's bound, not the white noise's
    assert abs(out["error_arcsec"]) < 5.0 * out["sigma_arcsec"]
    text = Path(out["records_file"]).read_text()
    assert "# index_s=0.2" in text and "# window_s=0.5" in text
    again = run_cli("fit", out["records_file"], "--model", "auto", "--json")
    assert again.returncode == 0, again.stderr
    refit = json.loads(again.stdout)
    # the records name their scenario and timing (the angles: the chip's 32-bit ones)
    assert abs(refit["heading_deg"] - out["heading_deg"]) < 1e-6
