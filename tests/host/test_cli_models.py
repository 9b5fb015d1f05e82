# SPDX-License-Identifier: Apache-2.0
"""`nsfpga fit --model ...`: the report's model keys and the one-line errors (exit 2)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from nsfpga.cli import main

CPR = 460_800


def records_csv(path: Path, n: int = 90, drift_v_per_s: float = 0.0,
                meta: tuple[str, ...] = ("# index_s=0.2", "# settle_s=2.5", "# window_s=0.5"),
                seed: int = 1) -> Path:
    rng = np.random.default_rng(seed)
    enc = np.floor(np.arange(n) * CPR / n + 0.5).astype(np.int64) % CPR
    theta = 2 * np.pi * enc / CPR
    t = np.arange(n) * 3.2 + 2.95
    y = 0.1 + 3.23 * np.cos(theta - math.radians(194.9167)) + drift_v_per_s * t \
        + rng.normal(0, 2.1e-3, n)
    lines = [f"# cpr={CPR}", *meta, "encoder,gyro_v"]
    lines += [f"{e},{float(v)!r}" for e, v in zip(enc, y, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


def fit_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    code = main(["fit", *args, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def one_line_error(capsys: pytest.CaptureFixture[str], args: list[str], *needles: str) -> str:
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2, (code, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("nsfpga: error: ")
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def test_fit_model_keys(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = records_csv(tmp_path / "r.csv", drift_v_per_s=20e-6)
    ls = fit_json(capsys, str(p))
    assert ls["model"] == "ls" and ls["model_terms"] == ["bias", "cos", "sin"]
    for model in ("drift", "harmonic", "gls", "auto"):
        extra = ["--gyro-model", "paper"] if model in ("gls", "auto") else []
        out = fit_json(capsys, str(p), "--model", model, *extra)
        for key in ("model", "model_terms", "heading_deg", "sigma_arcsec", "residual_std_v",
                    "ls_heading_deg", "coefficients"):
            assert key in out, (model, key)
        assert out["ls_heading_deg"] == ls["heading_deg"]
        if model == "drift":
            assert out["heading_deg"] != ls["heading_deg"]
        if model == "harmonic":  # positions evenly spread: the harmonics are orthogonal
            assert out["heading_deg"] == pytest.approx(ls["heading_deg"], abs=1e-9)
    gls0 = fit_json(capsys, str(p), "--model", "gls", "--gyro-model", "paper",
                    "--drift-degree", "0")
    # white noise, windows of one length: gls is LS, its sigma the known noise's
    assert gls0["heading_deg"] == pytest.approx(ls["heading_deg"], abs=1e-9)
    assert gls0["sigma_arcsec"] == pytest.approx(20.0, rel=0.02)
    drift = fit_json(capsys, str(p), "--model", "drift", "--drift-degree", "1")
    assert drift["model_terms"] == ["bias", "cos", "sin", "t1"]
    assert "0.2 s index + 2.5 s settle + 0.5 s window" in drift["time_axis"]
    assert abs(drift["heading_deg"] - 194.9167) * 3600 < 4 * drift["sigma_arcsec"]
    auto = fit_json(capsys, str(p), "--model", "auto")
    assert auto["model"] == "drift"
    assert auto["model_choice"]["chosen"] == "drift" and "BIC" in auto["model_choice"]["why"]
    harm = fit_json(capsys, str(p), "--model", "harmonic", "--harmonics", "4")
    assert harm["model_terms"][-2:] == ["cos4", "sin4"]
    gls = fit_json(capsys, str(p), "--model", "gls", "--gyro-model", "paper",
                   "--drift-degree", "1")
    assert gls["gyro_model"]["source"] == "scenario paper"
    assert gls["model_terms"] == ["bias", "cos", "sin", "t1"]
    assert gls["heading_deg"] == pytest.approx(drift["heading_deg"], abs=1e-9)  # white: OLS


def test_fit_model_text(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = records_csv(tmp_path / "r.csv", drift_v_per_s=20e-6)
    assert main(["fit", str(p), "--model", "auto"]) == 0
    out = capsys.readouterr().out
    assert "model              drift (bias, cos, sin, t1" in out
    assert "model choice       auto: drift" in out
    assert "plain LS heading" in out
    assert main(["fit", str(p)]) == 0
    assert "model " not in capsys.readouterr().out  # ls: today's text


def test_gyro_model_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = records_csv(tmp_path / "r.csv")
    desc = tmp_path / "allan.json"
    desc.write_text(json.dumps({"scale_v_per_deg_h": 0.3037, "arw_deg_rt_h": 8.15e-5,
                                "bias_instability_deg_h": 0.001, "rrw_deg_h_rt_h": None}))
    out = fit_json(capsys, str(p), "--model", "gls", "--gyro-model", str(desc))
    assert out["model"] == "gls" and out["gls_chi2_dof"] > 0


@pytest.mark.parametrize(("extra", "needles"), [
    (["--model", "best"], ("--model must be one of ls, drift, harmonic, gls, auto",)),
    (["--model", "harmonic", "--harmonics", "1"], ("--harmonics must be 2..32",)),
    (["--model", "drift", "--drift-degree", "0"], ("--drift-degree must be 1..8",)),
    (["--criterion", "hqc"], ("--criterion must be one of bic, aic",)),
    (["--model", "gls"], ("--gyro-model is needed for model gls",)),
    (["--model", "gls", "--gyro-model", "nowhere"], ("--gyro-model", "unknown scenario")),
])
def test_model_flag_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                           extra: list[str], needles: tuple[str, ...]) -> None:
    p = records_csv(tmp_path / "r.csv", meta=())
    one_line_error(capsys, ["fit", str(p), *extra], *needles)


def test_description_missing_keys(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = records_csv(tmp_path / "r.csv")
    desc = tmp_path / "bad.json"
    desc.write_text(json.dumps({"scale_v_per_deg_h": 0.3, "arw_deg_rt_h": 1e-4}))
    one_line_error(capsys, ["fit", str(p), "--model", "gls", "--gyro-model", str(desc)],
                   "--gyro-model", "missing key(s) bias_instability_deg_h, rrw_deg_h_rt_h")


def test_too_few_positions(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = records_csv(tmp_path / "r.csv", n=6)
    one_line_error(capsys, ["fit", str(p), "--model", "harmonic"], "r.csv",
                   "model harmonic has 7 terms", "6 positions are too few (at least 8)")
    one_line_error(capsys, ["fit", str(p), "--model", "drift", "--drift-degree", "3"],
                   "model drift has 6 terms", "at least 7")


def test_seek_flags_checked_before_the_seek(capsys: pytest.CaptureFixture[str]) -> None:
    """A bad model flag stops `seek` before any instrument is opened."""
    one_line_error(capsys, ["seek", "--model", "harmonic", "--harmonics", "0"],
                   "--harmonics must be 2..32")
    one_line_error(capsys, ["seek", "--port", "/dev/nonexistent-nsfpga", "--model", "gls"],
                   "--gyro-model is needed for model gls")
    one_line_error(capsys, ["seek", "--positions", "6", "--model", "harmonic"],
                   "--positions 6 are too few for --model harmonic (at least 8)")


def test_help_lists_the_models(capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("fit", "seek"):
        with pytest.raises(SystemExit):
            from nsfpga.cli.parser import build_parser

            build_parser().parse_args([cmd, "--help"])
        out = capsys.readouterr().out
        for text in ("--model", "--drift-degree", "--harmonics", "--gyro-model",
                     "--criterion", "least-squares models", "generalised least squares"):
            assert text in out, (cmd, text)
