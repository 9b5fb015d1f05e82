# SPDX-License-Identifier: Apache-2.0
"""Scenario files (nsfpga.sim.scenario): loading, defaults from paper, one-line errors, the
plant inputs they become, SimOptions' overrides, the CLI and the documentation."""

from __future__ import annotations

import json
import math
import re
from dataclasses import fields, replace
from pathlib import Path

import pytest

from nsfpga import cli
from nsfpga.errors import InputError
from nsfpga.options import OptionError, SimOptions
from nsfpga.sim.instrument import SimProfile, SimulatedInstrument
from nsfpga.sim.scenario import (
    EARTH_RATE_DEG_H,
    SECTIONS,
    Scenario,
    list_scenarios,
    load_scenario,
    paper,
    scenarios_dir,
)

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = {"paper", "nav-fog", "tactical-fog", "dtg-warmup", "rough-turntable"}


def write(tmp: Path, text: str, name: str = "world.toml") -> Path:
    path = tmp / name
    path.write_text(text)
    return path


# ------------------------------------------------------------------------ the paper world

def test_paper_reaches_the_plant_as_todays_doubles() -> None:
    p = paper()
    # the historic plant: 3.23 V x cos(lat) / cos(45 deg), 2.1 mV per window, bias 0.1 V
    assert p.amplitude_v == 3.23
    assert p.noise_mv == 2.1
    assert p.gyro.bias_v == 0.1 and p.gyro.seed == 1
    assert (p.site.latitude_deg, p.site.heading_deg) == (45.0, 194.9167)
    for lat in (20.0, -30.0, 60.0, 0.0):
        legacy = 3.23 * math.cos(lat * math.pi / 180.0) / math.cos(45.0 * math.pi / 180.0)
        assert p.with_overrides(latitude_deg=lat).amplitude_v == legacy
    assert EARTH_RATE_DEG_H == pytest.approx(15.041, abs=1e-3)
    assert p.gyro.scale_v_per_deg_h == pytest.approx(0.3037, abs=1e-4)
    assert p.gyro.arw_deg_rt_h == pytest.approx(8.15e-5, rel=1e-3)
    # every other term is off
    assert all(getattr(p.turntable, k) == 0 for k in
               ("index_error_arcsec", "axis_tilt_arcsec", "ring_deg_h"))
    assert (p.turntable.index_s, p.turntable.settle_s, p.turntable.window_s) == (0.2, 2.5, 0.5)
    # the dataclass defaults are the paper file's values
    for section in SECTIONS:
        assert getattr(p, section) == getattr(Scenario(), section)


def test_simulated_instrument_of_paper_gets_the_legacy_options() -> None:
    sim = SimulatedInstrument.from_scenario("paper", SimProfile())
    args = dict(a.split("=", 1) for a in sim.args)
    assert args["--amplitude-v"] == "3.23" and args["--noise-mv"] == "2.1"
    assert args["--bias-v"] == "0.1" and args["--seed"] == "1"
    assert args["--heading-deg"] == "194.9167" and args["--latitude-deg"] == "45.0"
    prof = SimProfile()
    assert float(args["--seconds-per-clk"]) == 0.5 / prof.window_clks
    assert int(args["--settle-clks"]) == prof.map_settle_clks == 64 + 2000 - 256
    assert int(args["--stop-quiet-clks"]) == prof.stop_quiet_clks
    # the end of a move: longer than the table's rest between two pulses, within the
    # core's stability wait
    gap = prof.step_period_clks - prof.counts_per_step * prof.clks_per_count
    assert gap < prof.stop_quiet_clks < prof.stable_clks
    for off in ("--bias-instability-deg-h", "--rrw-deg-h-rt-h", "--index-error-arcsec",
                "--axis-tilt-arcsec", "--eccentricity-arcsec", "--ring-deg-h"):
        assert float(args[off]) == 0.0
    assert sim.scenario is not None and sim.scenario.name == "paper"
    with pytest.raises(InputError, match="seed comes from the scenario"):
        SimulatedInstrument.from_scenario("paper", seed=3)


# ------------------------------------------------------------------------ shipped files

def test_shipped_scenarios() -> None:
    found = list_scenarios()
    assert {s.name for s in found} == SHIPPED and found[0].name == "paper"
    for info in found:
        assert info.file.parent == scenarios_dir() and info.file.is_file()
        assert info.description and "\n" not in info.description
        s = load_scenario(info.name)
        assert s.name == info.name and s.file == info.file
        assert "SPDX-License-Identifier: Apache-2.0" in info.file.read_text().splitlines()[0]
    nav, tac, dtg, rough = (load_scenario(n) for n in
                            ("nav-fog", "tactical-fog", "dtg-warmup", "rough-turntable"))
    assert (nav.gyro.arw_deg_rt_h, nav.gyro.bias_instability_deg_h) == (0.002, 0.003)
    assert 0.05 <= tac.gyro.arw_deg_rt_h <= 0.1 and 0.5 <= tac.gyro.bias_instability_deg_h <= 1
    assert 0.01 <= dtg.gyro.bias_instability_deg_h <= 0.05 and dtg.gyro.warmup_deg_h > 0
    assert rough.turntable.index_error_arcsec > 0 and rough.turntable.axis_tilt_arcsec >= 10
    assert rough.turntable.ring_deg_h > 0 and rough.encoder.eccentricity_arcsec > 0
    # each has its own seed; the white noise per sample stays inside the ADC's +-10 V
    assert len({s.gyro.seed for s in (paper(), nav, tac, dtg, rough)}) == 5
    for s in (nav, tac, dtg, rough):
        per_sample_v = s.noise_mv * 1e-3 * math.sqrt(SimProfile().window_samples)
        assert abs(s.gyro.bias_v) + s.amplitude_v + 5 * per_sample_v < 10.0, s.name


def test_missing_keys_take_the_paper_values(tmp_path: Path) -> None:
    s = load_scenario(write(tmp_path, 'description = "mine"\n[gyro]\narw_deg_rt_h = 0.01\n'
                                      "[turntable]\nring_deg_h = 1\nring_tau_s = 2\n"))
    assert s.name == "world" and s.description == "mine"
    assert s.gyro == replace(paper().gyro, arw_deg_rt_h=0.01)
    assert s.turntable == replace(paper().turntable, ring_deg_h=1.0, ring_tau_s=2.0)
    assert s.site == paper().site and s.encoder == paper().encoder
    assert isinstance(s.turntable.ring_deg_h, float)  # an integer is taken as a number
    empty = load_scenario(write(tmp_path, "", "empty.toml"))
    assert (empty.site, empty.gyro, empty.turntable, empty.encoder) == (
        paper().site, paper().gyro, paper().turntable, paper().encoder)


BAD = [
    ("[gyro]\narv_deg_rt_h = 1\n", "[gyro] unknown key 'arv_deg_rt_h'"),
    ("[table]\nx = 1\n", "unknown section or key 'table'"),
    ("speed = 3\n", "unknown section or key 'speed'"),
    ("gyro = 3\n", "[gyro] must be a table"),
    ('[gyro]\nbias_v = "0.1"\n', "[gyro] bias_v must be a number, got '0.1'"),
    ("[gyro]\nbias_v = true\n", "[gyro] bias_v must be a number"),
    ("[gyro]\nseed = 1.5\n", "[gyro] seed must be an integer"),
    ("[gyro]\nseed = -1\n", "[gyro] seed must be >= 0"),
    ("[gyro]\narw_deg_rt_h = -1e-3\n", "[gyro] arw_deg_rt_h must be >= 0"),
    ("[gyro]\nbias_instability_deg_h = -0.1\n", "[gyro] bias_instability_deg_h must be >= 0"),
    ("[gyro]\nrrw_deg_h_rt_h = -1\n", "[gyro] rrw_deg_h_rt_h must be >= 0"),
    ("[gyro]\nscale_v_per_deg_h = 0\n", "[gyro] scale_v_per_deg_h must be > 0"),
    ("[gyro]\nwarmup_deg_h = 1\n", "[gyro] warmup_tau_s must be > 0 when warmup_deg_h"),
    ("[site]\nlatitude_deg = 90\n", "[site] latitude_deg must be < 90"),
    ("[turntable]\naxis_tilt_dir_deg = 360\n", "[turntable] axis_tilt_dir_deg must be < 360"),
    ("[site]\nheading_deg = nan\n", "[site] heading_deg must be finite"),
    ("[turntable]\nindex_error_arcsec = -2\n", "[turntable] index_error_arcsec must be >= 0"),
    ("[turntable]\nwindow_s = 0\n", "[turntable] window_s must be > 0"),
    ("[turntable]\nring_deg_h = 1\n", "[turntable] ring_tau_s must be > 0 when ring_deg_h"),
    ("[encoder]\neccentricity_arcsec = -1\n", "[encoder] eccentricity_arcsec must be >= 0"),
    ("description = 3\n", "description must be a string"),
    ("[gyro\n", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_files_are_one_line_errors(tmp_path: Path, text: str, message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_scenario(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}: ") and message in msg and "\n" not in msg, msg


def test_unknown_names_and_paths(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"^moon: unknown scenario \(shipped: paper, "):
        load_scenario("moon")
    with pytest.raises(InputError, match="no such scenario file"):
        load_scenario(tmp_path / "none.toml")
    with pytest.raises(InputError, match="no such scenario file"):
        load_scenario(str(tmp_path / "none.toml"))
    # a name that is a file in the working directory is read as that file
    assert load_scenario(str(write(tmp_path, "[gyro]\nseed = 9\n", "x.toml"))).gyro.seed == 9
    assert load_scenario(paper()) == paper()


# ------------------------------------------------------------------------ SimOptions

def test_sim_options_override_only_what_is_given(tmp_path: Path) -> None:
    assert SimOptions().world() == paper()
    w = SimOptions(heading_deg=87.3, seed=4).world()
    assert (w.site.heading_deg, w.gyro.seed, w.site.latitude_deg, w.noise_mv) == (
        87.3, 4, 45.0, 2.1)
    assert SimOptions(heading_deg=-10.0).world().site.heading_deg == -10.0  # as before
    nav = SimOptions(scenario="nav-fog").world()
    assert nav == load_scenario("nav-fog")
    over = SimOptions(scenario="nav-fog", latitude_deg=30.0, noise_mv=5.0).world()
    assert over.site.latitude_deg == 30.0 and over.noise_mv == 5.0
    assert over.gyro == nav.gyro and over.site.heading_deg == nav.site.heading_deg
    path = write(tmp_path, "[site]\nheading_deg = 10.0\n")
    assert SimOptions(scenario=path).world().site.heading_deg == 10.0
    assert SimOptions(scenario=str(path), heading_deg=20).world().site.heading_deg == 20.0
    with pytest.raises(OptionError) as err:
        SimOptions(scenario=write(tmp_path, "[gyro]\narw_deg_rt_h = -1\n", "neg.toml"))
    assert err.value.field == "scenario" and "[gyro] arw_deg_rt_h" in str(err.value)
    with pytest.raises(OptionError, match="scenario"):
        SimOptions(scenario=3)  # type: ignore[arg-type]


def test_cli_scenario_flags(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from nsfpga.cli.commands import seek_options, sim_options

    parser = cli.build_parser()
    a = seek_options(parser.parse_args(["seek", "--scenario", "rough-turntable"]))
    assert a.sim == SimOptions(scenario="rough-turntable")
    b = seek_options(parser.parse_args(["seek", "--scenario", "dtg-warmup", "--sim-seed", "3"]))
    assert b.sim.world().gyro.seed == 3 and b.sim.world().gyro.warmup_deg_h == 0.3
    lw = sim_options(parser.parse_args(["load-weights", "w.json", "--scenario", "nav-fog"]))
    assert lw == SimOptions(scenario="nav-fog")
    bad = write(tmp_path, "[turntable]\nsettle_s = -1\n")
    assert cli.main(["seek", "--scenario", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"nsfpga: error: --scenario {bad}: ")
    assert "[turntable] settle_s must be >= 0" in err[0]
    assert cli.main(["seek", "--scenario", "moon"]) == 2
    assert "--scenario moon: unknown scenario" in capsys.readouterr().err
    assert cli.main(["load-weights", "w.json", "--scenario", "moon"]) == 2
    assert "--scenario" in capsys.readouterr().err


def test_cli_scenarios_list(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert all(re.search(rf"^{name} ", out, re.M) for name in SHIPPED)
    assert cli.main(["scenarios", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in doc][0] == "paper" and {d["name"] for d in doc} == SHIPPED
    assert all(set(d) == {"name", "description", "file"} and Path(d["file"]).is_file()
               for d in doc)


# ------------------------------------------------------------------------ the documentation

def test_docs_name_every_key_and_scenario() -> None:
    text = (ROOT / "docs" / "scenarios.md").read_text()
    for section, (cls, keys) in SECTIONS.items():
        assert f"[{section}]" in text
        assert set(keys) == {f.name for f in fields(cls)}
        for key in keys:
            assert f"`{key}`" in text, key
    for name in SHIPPED:
        assert f"`{name}`" in text, name
    assert "bias_v" in text and "0.1" in text
