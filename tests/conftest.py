"""Shared pytest setup: import paths and the simulator parameter."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
for p in (TESTS, TESTS / "rtl", ROOT / "host"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

# cocotb's simulator process imports the test modules by name; let it find them.
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(TESTS), str(TESTS / "rtl"), str(ROOT / "host"), os.environ.get("PYTHONPATH", "")]
)

from hdl_runner import SIMULATORS  # noqa: E402


@pytest.fixture(params=SIMULATORS)
def sim(request: pytest.FixtureRequest) -> str:
    """Each block test runs once per simulator (Icarus and Verilator)."""
    return request.param
