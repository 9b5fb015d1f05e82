"""Accuracy of whole seeks: the Monte-Carlo of bench/monte_carlo.py, through the full RTL.

60 seeks of the paper scenario with spread headings (a fifth of them within 0.01 deg of
north, from either side). The RMS error must stay within 1.3x the Cramer-Rao bound of
eq. 12 (20.0") and the mean error under 10"; the figures are printed.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

import monte_carlo  # noqa: E402


def test_monte_carlo_against_cramer_rao(capsys: pytest.CaptureFixture[str]) -> None:
    fig = monte_carlo.run(seeds=60, positions=90, workers=1)
    with capsys.disabled():
        print("\n" + monte_carlo.format_figures(fig))
    assert fig["crb_arcsec"] == pytest.approx(20.0, abs=0.05)
    assert fig["rms_over_crb"] < 1.3
    assert abs(fig["mean_arcsec"]) < 10.0
    assert fig["worst_onchip_vs_float64_arcsec"] < 1.0
    # the reported 1-sigma is an honest estimate of the spread
    assert 0.8 < fig["mean_sigma_arcsec"] / fig["crb_arcsec"] < 1.2
