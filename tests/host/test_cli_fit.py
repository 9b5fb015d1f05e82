# SPDX-License-Identifier: Apache-2.0
"""`nsfpga fit` (and the seek options) through the real console script."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from nsfpga import cli
from nsfpga.estimation.ls import crb_arcsec, fit_ls, wrap_deg_diff
from nsfpga.io.records import RecordWriter
from nsfpga.io.report import JSON_KEYS, format_dms

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / ".venv" / "bin" / "nsfpga"
CPR = 460_800
TRUTH_DEG = 194.9167
AMPLITUDE_V = 3.23
NOISE_V = 2.1e-3


def run(*args: str) -> subprocess.CompletedProcess[str]:
    cmd = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "nsfpga.cli"]
    env = dict(os.environ)
    env.pop("NSFPGA_DEBUG", None)
    return subprocess.run(
        [*cmd, *args], capture_output=True, text=True, timeout=60, env=env, check=False
    )


def model_csv(
    path: Path,
    n: int = 90,
    heading: float = TRUTH_DEG,
    noise: float = NOISE_V,
    cpr: int = CPR,
    seed: int = 1,
    comment_cpr: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """A plain CSV (header encoder,gyro_v,t_s plus an ignored column) from the model."""
    rng = np.random.default_rng(seed)
    enc = np.floor(np.arange(n) * cpr / n + 0.5).astype(np.int64) % cpr
    theta = 2 * np.pi * enc / cpr
    y = 0.4 + AMPLITUDE_V * np.cos(theta - math.radians(heading)) + rng.normal(0, noise, n)
    lines = [f"# cpr={cpr}"] if comment_cpr else []
    lines.append("index,encoder,gyro_v,t_s,label")
    rows = enumerate(zip(enc, y, strict=True))
    lines += [f"{i},{e},{float(v)!r},{3.0 * i},p{i}" for i, (e, v) in rows]
    path.write_text("\n".join(lines) + "\n")
    return theta, y


def check_error(proc: subprocess.CompletedProcess[str], code: int, *needles: str) -> str:
    assert proc.returncode == code, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("nsfpga: error: ")
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def test_fit_json(tmp_path: Path) -> None:
    p = tmp_path / "seek.csv"
    theta, y = model_csv(p)
    proc = run("fit", str(p), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert set(JSON_KEYS) - {"truth_heading_deg"} <= set(out)
    assert "truth_heading_deg" not in out
    assert out["source"] == "file"
    assert out["records_file"] == str(p)
    assert out["method"] == "ls"
    assert out["positions"] == 90
    assert out["complete"] is True
    assert out["onchip_heading_deg"] is None
    assert out["host_formula_heading_deg"] is None
    crb = crb_arcsec(90, NOISE_V, AMPLITUDE_V)
    assert abs(wrap_deg_diff(out["heading_deg"], TRUTH_DEG) * 3600) < 5 * crb
    assert out["sigma_arcsec"] == pytest.approx(crb, rel=0.3)
    assert out["amplitude_v"] == pytest.approx(AMPLITUDE_V, rel=1e-3)
    assert out["bias_v"] == pytest.approx(0.4, abs=1e-3)
    assert out["residual_std_v"] == pytest.approx(NOISE_V, rel=0.3)
    # The subprocess reports exactly what the library computes.
    fit = fit_ls(theta, y)
    assert out["heading_deg"] == pytest.approx(fit.heading_deg, abs=1e-12)
    assert out["residual_sum_v"] == pytest.approx(fit.residual_sum_v, abs=1e-12)


def test_fit_text(tmp_path: Path) -> None:
    p = tmp_path / "seek.csv"
    theta, y = model_csv(p, n=91, heading=359.999, noise=0.0)
    proc = run("fit", str(p))
    assert proc.returncode == 0, proc.stderr
    fit = fit_ls(theta, y)
    assert abs(wrap_deg_diff(fit.heading_deg, 359.999)) < 1e-9
    assert format_dms(fit.heading_deg) in proc.stdout
    for word in ("heading", "amplitude", "bias", "residual std", "positions", "91", "ls", str(p)):
        assert word in proc.stdout
    assert proc.stderr == ""


@pytest.mark.parametrize("heading", [0.0, 180.0, 359.999, 45.5])
def test_fit_headings_and_cpr(tmp_path: Path, heading: float) -> None:
    p = tmp_path / "c.csv"
    model_csv(p, n=7, heading=heading, noise=0.0, cpr=1000)
    proc = run("fit", str(p), "--json", "--cpr", "1000")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert 0.0 <= out["heading_deg"] < 360.0
    assert abs(wrap_deg_diff(out["heading_deg"], heading)) * 3600 < 1e-6
    # Without --cpr the default 460800 gives a wrong heading; the metadata line fixes it.
    q = tmp_path / "m.csv"
    model_csv(q, n=7, heading=heading, noise=0.0, cpr=1000, comment_cpr=True)
    out2 = json.loads(run("fit", str(q), "--json").stdout)
    assert abs(wrap_deg_diff(out2["heading_deg"], heading)) * 3600 < 1e-6


def test_fit_seek_records_file(tmp_path: Path) -> None:
    """A records file written by RecordWriter: truth, status and the on-chip heading."""
    rng = np.random.default_rng(3)
    lsb = 10.0 / 2**23
    n = 36
    w = RecordWriter(
        "sim", cpr=CPR, adc_fs_v=10.0, folder=tmp_path,
        meta={"positions": n, "truth_heading_deg": TRUTH_DEG},
    )
    for i in range(n):
        enc = round(i * CPR / n) % CPR
        v = 0.1 + AMPLITUDE_V * math.cos(2 * math.pi * enc / CPR - math.radians(TRUTH_DEG))
        window = 1000
        sum_y = round((v + rng.normal(0, NOISE_V)) / lsb * window)
        w.write(i, enc, window, sum_y, sum_y * sum_y // window, 0)
    w.finish("complete", onchip_heading_deg=TRUTH_DEG + 1e-4, host_formula_heading_deg=TRUTH_DEG)
    out = json.loads(run("fit", str(w.path), "--json").stdout)
    assert out["truth_heading_deg"] == TRUTH_DEG
    assert out["complete"] is True
    assert out["error_arcsec"] == pytest.approx(
        wrap_deg_diff(out["heading_deg"], TRUTH_DEG) * 3600, abs=1e-9
    )
    assert abs(out["error_arcsec"]) < 5 * crb_arcsec(n, NOISE_V, AMPLITUDE_V)
    assert out["onchip_minus_host_arcsec"] == pytest.approx(0.36, abs=1e-6)
    text = run("fit", str(w.path)).stdout
    assert "truth" in text and "error" in text and "on-chip" in text


def test_fit_incomplete_file(tmp_path: Path) -> None:
    w = RecordWriter("serial", cpr=CPR, adc_fs_v=10.0, folder=tmp_path)
    for i in range(8):
        enc = i * CPR // 16
        w.write(i, enc, 10, round(1e10 * math.cos(2 * math.pi * enc / CPR)), 0, 0)
    w.finish("incomplete: index timeout at position 8")
    proc = run("fit", str(w.path), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["complete"] is False
    assert out["positions"] == 8
    assert abs(wrap_deg_diff(out["heading_deg"], 0.0)) * 3600 < 1e-2
    assert "incomplete" in run("fit", str(w.path)).stdout


GOOD = "encoder,gyro_v\n0,1\n115200,0\n230400,-1\n345600,0\n"
BAD_INPUTS = [
    ("empty", "", [], "empty"),
    ("comments", "# nsfpga records v1\n", [], "no header"),
    ("nocol", "encoder,volts\n0,1\n1,2\n2,3\n3,4\n", [], "'gyro_v'"),
    ("text", "encoder,gyro_v\n0,1\n1,x\n2,3\n3,4\n", [], "line 3"),
    ("nan", "encoder,gyro_v\n0,1\n1,2\n2,nan\n3,4\n", [], "line 4"),
    ("inf", "encoder,gyro_v\n0,1\n1,2\n2,3\n3,inf\n", [], "line 5"),
    ("few", "encoder,gyro_v\n0,1\n1,2\n2,3\n", [], "at least 4"),
    ("frac", "encoder,gyro_v\n0,1\n1.5,2\n2,3\n3,4\n", [], "whole count"),
    ("range", "encoder,gyro_v\n0,1\n460800,2\n2,3\n3,4\n", [], "outside"),
    ("negative", "encoder,gyro_v\n0,1\n-3,2\n2,3\n3,4\n", [], "outside"),
    ("same", "encoder,gyro_v\n5,1\n5,2\n5,3\n5,4\n", [], "same"),
    ("two-angles", "encoder,gyro_v\n0,1\n230400,2\n0,3\n230400,4\n", [], "two directions"),
    ("cpr-zero", GOOD, ["--cpr", "0"], "positive"),
    ("cpr-negative", GOOD, ["--cpr", "-4"], "positive"),
    ("cpr-small", GOOD, ["--cpr", "1000"], "outside 0..999"),
    ("meta-cpr", "# cpr=x\n" + GOOD, [], "cpr"),
]


@pytest.mark.parametrize(
    ("name", "content", "extra", "needle"), BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS]
)
def test_fit_bad_input(tmp_path: Path, name: str, content: str, extra: list, needle: str) -> None:
    p = tmp_path / f"{name}.csv"
    p.write_text(content)
    line = check_error(run("fit", str(p), *extra), 2, needle)
    assert str(p) in line


def test_fit_bad_paths(tmp_path: Path) -> None:
    check_error(run("fit", str(tmp_path / "missing.csv")), 2, "no such file", "missing.csv")
    check_error(run("fit", str(tmp_path)), 2, "directory")
    b = tmp_path / "bin.csv"
    b.write_bytes(bytes(range(128, 256)))
    check_error(run("fit", str(b)), 2, "not a text")


@pytest.mark.parametrize(
    "args",
    [["fit"], ["fit", "a.csv", "--cpr", "abc"], ["fit", "a.csv", "--bogus"], [], ["frobnicate"],
     ["seek", "--positions", "ten"], ["seek", "--sim-heading", "nan"]],
)
def test_usage_errors(args: list[str]) -> None:
    proc = run(*args)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stdout + proc.stderr
    assert "usage:" in proc.stderr and "error:" in proc.stderr


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["fit", "--help"], "gyro_v"),
        (["seek", "--help"], "--sim-noise-mv"),
        (["--help"], "seek"),
    ],
)
def test_help(args: list[str], needle: str) -> None:
    proc = run(*args)
    assert proc.returncode == 0
    assert needle in proc.stdout and "usage:" in proc.stdout
    assert proc.stderr == ""


def test_help_explains_defaults() -> None:
    text = run("seek", "--help").stdout
    for default in ("115200", "90", "194.9167", "45.0", "2.1", "paper: 1)", "(default: paper"):
        assert default in text
    assert "fit" in run("--help").stdout


SEEK_BAD = [
    (["--positions", "3"], "--positions"),
    (["--positions", "4097"], "--positions"),
    (["--baud", "0"], "--baud"),
    (["--baud", "-9600"], "--baud"),
    (["--sim-latitude", "90"], "--sim-latitude"),
    (["--sim-latitude", "-90"], "--sim-latitude"),
    (["--sim-latitude", "123"], "--sim-latitude"),
    (["--sim-noise-mv", "-0.1"], "--sim-noise-mv"),
    (["--sim-seed", "-1"], "--sim-seed"),
]


@pytest.mark.parametrize(("args", "needle"), SEEK_BAD, ids=[" ".join(a) for a, _ in SEEK_BAD])
def test_seek_option_errors(
    args: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["seek", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("nsfpga: error: ") and needle in err[0]


def test_seek_option_error_subprocess() -> None:
    check_error(run("seek", "--positions", "3"), 2, "--positions")


def test_seek_options_become_the_api_dataclasses() -> None:
    """The parsed seek options reach the API as its dataclasses, defaults included."""
    from nsfpga.cli.commands import seek_options
    from nsfpga.options import BpOptions, Connection, SeekPlan, SimOptions

    parser = cli.build_parser()
    a = seek_options(parser.parse_args(["seek"]))
    assert a.connection == Connection(port=None, baud=115200)
    # no --sim-* flag: nothing overridden, the paper scenario's world (today's defaults)
    assert a.sim == SimOptions() and a.sim.scenario == "paper"
    world = a.sim.world()
    assert (world.site.heading_deg, world.site.latitude_deg, world.gyro.seed,
            world.noise_mv) == (194.9167, 45.0, 1, 2.1)
    explicit = SimOptions(heading_deg=194.9167, latitude_deg=45.0, seed=1, noise_mv=2.1).world()
    assert (explicit.site, explicit.amplitude_v, explicit.noise_mv) == (
        world.site, world.amplitude_v, world.noise_mv)
    assert a.plan == SeekPlan(positions=90, timing=None, settle_s=2.5, window_samples=500)
    assert a.method == "ls" and a.bp == BpOptions()
    argv = ["seek", "--port", "socket://localhost:1", "--baud", "9600", "--positions", "5",
            "--sim-heading", "10", "--sim-latitude", "-30", "--sim-seed", "4",
            "--sim-noise-mv", "0", "--timing", "sim", "--settle-s", "0.5",
            "--window-samples", "7", "--method", "all", "--hidden", "3", "--seed", "9"]
    b = seek_options(parser.parse_args(argv))
    assert b.connection == Connection(port="socket://localhost:1", baud=9600)
    assert b.sim == SimOptions(heading_deg=10.0, latitude_deg=-30.0, seed=4, noise_mv=0.0)
    assert (b.plan.positions, b.plan.timing, b.plan.settle_s, b.plan.window_samples) == (
        5, "sim", 0.5, 7)
    assert b.method == "all" and (b.bp.hidden, b.bp.seed) == (3, 9)


def test_errors_from_handlers(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]):
    from nsfpga.cli import commands
    from nsfpga.errors import DeviceError

    monkeypatch.delenv("NSFPGA_DEBUG", raising=False)

    def raise_(exc: BaseException):
        def handler(args):
            raise exc
        return handler

    cases = [
        (KeyboardInterrupt(), 130, "nsfpga: interrupted"),
        (DeviceError("no reply from\nthe port"), 1, "nsfpga: error: no reply from the port"),
        (ZeroDivisionError("oops"), 1, "nsfpga: error: internal error: ZeroDivisionError"),
    ]
    for exc, code, start in cases:
        monkeypatch.setitem(commands.COMMANDS, "fit", raise_(exc))
        assert cli.main(["fit", "x.csv"]) == code
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(start), err


def dms_value(text: str) -> float:
    """Degrees from a format_dms string (an independent parse)."""
    d, rest = text.split("° ")
    m, rest = rest.split("' ")
    return int(d) + int(m) / 60 + float(rest.rstrip('"')) / 3600


def test_format_dms() -> None:
    assert format_dms(194 + 55 / 60 + 5.2 / 3600) == "194° 55' 05.2\""
    # 59.96" rounds up into the next minute, and 59' 59.96" into the next degree.
    assert format_dms(10 + 59 / 60 + 59.96 / 3600) == "11° 00' 00.0\""
    assert format_dms(10 + 20 / 60 + 59.96 / 3600) == "10° 21' 00.0\""
    assert format_dms(359.99999) == "0° 00' 00.0\""
    assert format_dms(360.0) == "0° 00' 00.0\""
    assert format_dms(0.0) == "0° 00' 00.0\""
    assert format_dms(12.5, 0) == "12° 30' 00\""
    assert format_dms(12.5, 3) == "12° 30' 00.000\""
    rng = np.random.default_rng(9)
    for deg in rng.uniform(0, 360, 2000):
        for dec in (0, 1, 3):
            text = format_dms(float(deg), dec)
            m, s = text.split("' ")[0].split("° ")[1], text.split("' ")[1].rstrip('"')
            assert 0 <= int(m) < 60 and 0 <= float(s) < 60
            assert len(s.split(".")[0]) == 2
            err = wrap_deg_diff(dms_value(text), float(deg)) * 3600
            assert abs(err) <= 0.5 * 10.0**-dec + 1e-6


def test_reports_in_process() -> None:
    from nsfpga.io.report import build_result, json_report, text_report

    theta = 2 * np.pi * np.arange(10) / 10
    fit = fit_ls(theta, 1.0 + np.cos(theta - 1.0) + 1e-3 * np.sin(3 * theta))
    res = build_result(
        fit,
        source="sim",
        records_file="/r.csv",
        onchip_heading_deg=57.3,
        host_formula_heading_deg=57.29,
        truth_heading_deg=math.degrees(1.0),
        complete=False,
        status="incomplete: timeout",
    )
    out = json.loads(json_report(res))
    assert set(JSON_KEYS) <= set(out)
    assert out["complete"] is False and out["source"] == "sim"
    assert out["onchip_minus_host_arcsec"] == pytest.approx(36.0)
    assert out["error_arcsec"] == pytest.approx(
        wrap_deg_diff(fit.heading_deg, math.degrees(1.0)) * 3600
    )
    text = text_report(res)
    for word in ("on-chip", "host formula", "+36.000\"", "truth", "incomplete: timeout"):
        assert word in text
    assert format_dms(fit.heading_deg) in text
    # Non-finite numbers become null; numpy scalars plain numbers.
    res2 = build_result(fit, source="file")
    res2["sigma_arcsec"] = float("inf")
    res2["positions"] = np.int64(10)
    out2 = json.loads(json_report(res2))
    assert out2["sigma_arcsec"] is None and out2["positions"] == 10
    assert "truth_heading_deg" not in out2 and out2["onchip_heading_deg"] is None
    with pytest.raises(ValueError):
        build_result(fit, source="usb")
