# SPDX-License-Identifier: Apache-2.0
"""docs/python-api.md's example runs as written, against the simulated instrument."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "python-api.md"


def example() -> str:
    blocks = re.findall(r"^```python\n(.*?)^```", DOC.read_text(), re.S | re.M)
    assert len(blocks) == 1, "docs/python-api.md should hold exactly one python example"
    return blocks[0]


def test_python_api_example_runs(tmp_path: Path) -> None:
    script = tmp_path / "example.py"
    script.write_text(example())
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT / "host"), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=900, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout
    m = re.search(r"heading ([0-9.]+) deg \+- ([0-9.]+)\" \(on chip ([0-9.]+) deg, "
                  r"truth ([0-9.]+)\)", out)
    assert m, out
    heading, sigma, onchip, truth = map(float, m.groups())
    # 24 positions, 2.1 mV per window, 3.23 V: the Cramer-Rao bound is 38.7"
    crb = math.sqrt(2 / 24) * 2.1e-3 / 3.23 * 180 / math.pi * 3600
    err = ((heading - truth + 180) % 360 - 180) * 3600
    assert truth == 87.3 and abs(err) < 5 * crb, out
    assert 0.5 * crb < sigma < 2 * crb, out
    assert abs((onchip - heading + 180) % 360 - 180) * 3600 < 5 * crb, out
    assert "24 records" in out and re.search(r"LS [0-9.]+ deg, BP [0-9.]+ deg", out), out
    assert "loaded a 1:5:1 network" in out, out
    assert len(list((tmp_path / "records").glob("seek-*.csv"))) == 1
    m = re.search(r"200 windows of 0.5 s back to back, ARW ([0-9.e-]+) deg/sqrt\(h\) \(truth "
                  r"([0-9.e-]+)\)", out)
    assert m, out
    arw, truth = map(float, m.groups())
    assert abs(arw / truth - 1) < 0.25, out  # 200 windows: the fit's 1 sigma is about 8 %
    assert len(list((tmp_path / "records").glob("record-*.csv"))) == 1
