"""The simulated instrument: its timing profile, its launcher, the plant and the pty UART.

The plant and UART tests run against a stub top (a UART loopback that keeps stepping the
table back and forth), so they need no other block; one smoke test uses the real core.
Every build is cached by source hash, so a session builds each variant at most once.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from nsfpga.errors import DeviceError, InputError
from nsfpga.simulator import (
    PAPER_POSITIONS,
    PAPER_SECONDS_PER_POSITION,
    SimProfile,
    SimulatedInstrument,
    build_simulator,
)

ROOT = Path(__file__).resolve().parents[2]

STUB_TOP = """\
`default_nettype none
// Test stub of nsfpga_top: uart_tx echoes uart_rx one clock later; step toggles every
// STEP_HALF clocks; dir runs 32 steps backward, then 32 forward, and so on.
module nsfpga_top #(
    parameter CLK_HZ = 50_000_000, parameter CLKS_PER_BIT = 434, parameter CPR = 460800,
    parameter DW = 24, parameter ADC_FS_UV = 10_000_000, parameter STEP_HALF = 40
) (
    input  wire clk, input wire rst,
    input  wire enc_a, input wire enc_b, input wire enc_z,
    input  wire adc_drdy, input wire [DW-1:0] adc_data,
    output wire step, output wire dir,
    input  wire uart_rx, output wire uart_tx,
    output wire led_busy, output wire led_done, output wire led_error
);
    reg [15:0] half;
    reg [7:0]  steps;
    reg        step_r;
    reg        tx_r;
    always @(posedge clk) begin
        if (rst) begin
            half <= 16'd0; steps <= 8'd0; step_r <= 1'b0; tx_r <= 1'b1;
        end else begin
            tx_r <= uart_rx;
            if (half == STEP_HALF - 1) begin
                half <= 16'd0;
                step_r <= ~step_r;
                if (step_r) steps <= steps + 8'd1;
            end else begin
                half <= half + 16'd1;
            end
        end
    end
    assign step = step_r;
    assign dir = steps[5];
    assign uart_tx = tx_r;
    assign led_busy = 1'b0;
    assign led_done = 1'b0;
    assign led_error = 1'b0;
endmodule
`default_nettype wire
"""


def _make_root(base: Path, top_text: str) -> Path:
    (base / "rtl").mkdir(parents=True)
    (base / "sim").mkdir()
    (base / "rtl" / "nsfpga_top.v").write_text(top_text)
    for src in sorted((ROOT / "sim").iterdir()):
        if src.suffix in (".cpp", ".h"):
            shutil.copy(src, base / "sim" / src.name)
    return base


@pytest.fixture(scope="session")
def stub_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _make_root(tmp_path_factory.mktemp("stub-root"), STUB_TOP)


@pytest.fixture(scope="session")
def stub_binary(stub_root: Path) -> Path:
    return build_simulator(SimProfile(), root=stub_root)


def _run(binary: Path, *args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(binary), *args], stdin=subprocess.DEVNULL, capture_output=True,
                          text=True, timeout=timeout)


# ------------------------------------------------------------------------ profile

def test_profile_consistency() -> None:
    p = SimProfile()
    assert 2 * p.step_half_clks >= p.counts_per_step * p.clks_per_count
    assert p.window_clks == p.window_samples * p.adc_period_clks
    cpos = p.clocks_per_position(PAPER_POSITIONS, 460_800)
    assert cpos > p.settle_clks + p.window_clks + p.stable_clks
    assert math.isclose(p.seconds_per_clk * cpos, PAPER_SECONDS_PER_POSITION, rel_tol=1e-12)
    assert p.seek_clocks(PAPER_POSITIONS) == PAPER_POSITIONS * cpos
    # one position of 4 deg needs ceil(5120 / 16) steps
    assert p.steps_per_position(90, 460_800) == math.ceil(460_800 / 90 / p.counts_per_step)
    # every plant option the profile sets is one the plant knows (checked below on the binary)
    assert all(a.startswith("--") and "=" in a for a in p.plant_args())
    assert p.build_parameters() == {"CLKS_PER_BIT": p.clks_per_bit}
    with pytest.raises(InputError):
        SimProfile(step_half_clks=10)  # 2 x 10 < 16 x 4: the table cannot follow
    with pytest.raises(InputError):
        SimProfile(window_samples=0)
    with pytest.raises(InputError):
        SimProfile(adc_period_clks=1)


@pytest.mark.parametrize("kwargs", [
    {"latitude_deg": 90.0}, {"latitude_deg": -90.0}, {"noise_mv": -0.1}, {"seed": -1},
    {"seed": 1.5}, {"amplitude_v": -1.0}, {"heading_deg": math.nan}, {"adc_fs_v": 0.0},
    {"step_error_counts": -1.0}, {"cpr": 2},
])
def test_instrument_rejects_bad_arguments(kwargs: dict[str, object]) -> None:
    with pytest.raises(InputError):
        SimulatedInstrument(SimProfile(), **kwargs)


def test_launch_failure_is_a_device_error(tmp_path: Path) -> None:
    dead = tmp_path / "dead-sim"
    dead.write_text("#!/bin/sh\necho 'plant: no luck' >&2\nexit 3\n")
    dead.chmod(0o755)
    sim = SimulatedInstrument(SimProfile(), binary=dead)
    with pytest.raises(DeviceError, match="no luck"):
        sim.start()
    assert not sim.running


def test_build_failure_is_a_device_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NSFPGA_CACHE", str(tmp_path / "cache"))
    root = _make_root(tmp_path / "broken", "module nsfpga_top(input wire clk);\n  oops\n")
    with pytest.raises(DeviceError, match="failed"):
        build_simulator(SimProfile(), root=root)
    assert not list((tmp_path / "cache").glob("sim-*/nsfpga-sim"))


# ------------------------------------------------------------------------ plant CLI

@pytest.mark.parametrize("args", [
    ["--bogus"], ["--latitude-deg", "90"], ["--noise-mv", "-1"], ["--seed", "-3"],
    ["--window-samples", "0"], ["--adc-period-clks", "1"], ["--heading-deg", "north"],
    ["--heading-deg"], ["--cpr", "12x"], ["--seconds-per-clk", "0"], ["--report-cps=1"],
    ["stray"],
])
def test_plant_rejects_bad_options(stub_binary: Path, args: list[str]) -> None:
    r = _run(stub_binary, *args)
    assert r.returncode == 2
    assert r.stdout == ""
    assert "nsfpga-sim:" in r.stderr


def test_plant_help_and_profile_options(stub_binary: Path) -> None:
    r = _run(stub_binary, "--help")
    assert r.returncode == 0 and "--heading-deg" in r.stdout
    r = _run(stub_binary, *SimProfile().plant_args(), "--max-cycles=10", "--no-stdin")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 1
    truth = json.loads(lines[0])["truth"]
    assert truth["window_samples"] == SimProfile().window_samples
    assert truth["clks_per_bit"] == SimProfile().clks_per_bit


def _trace(binary: Path, *args: str) -> tuple[dict[str, object], list[list[float]]]:
    r = _run(binary, "--no-stdin", "--trace-every=1", *args)
    assert r.returncode == 0, r.stderr[-2000:]
    truth = json.loads(r.stdout.splitlines()[0])["truth"]
    rows = [[float(v) for v in line.split()[1:]] for line in r.stderr.splitlines()
            if line.startswith("T ")]
    return truth, rows


def _gyro_code(truth: dict[str, object], cyc: float, angle: float, spc: float) -> float:
    theta = 2 * math.pi * angle / float(truth["cpr"])
    psi = math.radians(float(truth["heading_deg"]))
    y = (float(truth["bias_v"]) + float(truth["drift_uv_s"]) * 1e-6 * cyc * spc
         + float(truth["amplitude_v"]) * math.cos(theta - psi))
    return y / float(truth["adc_fs_v"]) * 2 ** (int(truth["adc_bits"]) - 1)


def test_plant_turntable_encoder_adc(stub_binary: Path) -> None:
    spc = 2e-4
    truth, rows = _trace(stub_binary, "--max-cycles=20000", "--noise-mv=0", "--heading-deg=30",
                         "--latitude-deg=30", "--drift-uv-s=50000", "--start-count=100",
                         f"--seconds-per-clk={spc}", "--seed=5")
    assert len(rows) == 20000
    assert math.isclose(float(truth["amplitude_v"]),
                        3.23 * math.cos(math.radians(30)) / math.cos(math.radians(45)))
    cpr, cps, cpc = int(truth["cpr"]), float(truth["counts_per_step"]), int(truth["clks_per_count"])
    period = int(truth["adc_period_clks"])
    errors, last_edge, wrapped, conversions = [], -10**9, False, 0
    for prev, row in zip(rows, rows[1:], strict=False):
        cyc, step, dr, cmd, angle, count, a, b, z, drdy, code = row
        count = int(count)
        # encoder: count = floor(angle) mod CPR, A/B from count mod 4, Z at count 0
        assert count in {math.floor(angle + d) % cpr for d in (-1e-6, 0, 1e-6)}
        q = count % 4
        assert (a, b) == (float(q in (1, 2)), float(q in (2, 3)))
        assert z == float(count == 0)
        wrapped |= count > cpr // 2
        # the table follows at most one count per clks_per_count clocks
        assert abs(angle - prev[4]) <= 1 / cpc + 1e-6
        if count != prev[5]:
            assert (prev[6], prev[7]) != (a, b) and (prev[6] == a or prev[7] == b)
            assert cyc - last_edge >= cpc
            last_edge = cyc
        # a rising step edge moves the command by counts_per_step (+ error) in direction dir
        if step and not prev[1]:
            move = (cmd - prev[3]) * (1 if dr else -1)
            errors.append(move - cps)
        else:
            assert cmd == prev[3]
        # ADC: drdy high for the first half of the period, data changes just before it rises
        if drdy and not prev[9]:
            assert cyc % period == 1
        if code != prev[10]:
            assert not drdy and not prev[9]
        if cyc % period == 0:
            conversions += 1
            assert abs(code - round(_gyro_code(truth, cyc, angle, spc))) <= 1
    assert wrapped, "the table should have gone below count 0"
    assert conversions > 300
    assert len(errors) > 200
    mean = sum(errors) / len(errors)
    sd = math.sqrt(sum((e - mean) ** 2 for e in errors) / (len(errors) - 1))
    assert abs(mean) < 0.1 and 0.22 < sd < 0.38  # sigma 0.3 counts per step


def test_plant_noise_and_determinism(stub_binary: Path) -> None:
    args = ("--max-cycles=20000", "--adc-period-clks=8", "--window-samples=16", "--noise-mv=2.1",
            "--seed=11", "--seconds-per-clk=1e-4")
    truth, rows = _trace(stub_binary, *args)
    resid = [row[10] - _gyro_code(truth, row[0], row[4], 1e-4) for row in rows
             if row[0] % 8 == 0]
    assert len(resid) == 2500
    lsb_mv = float(truth["adc_fs_v"]) / 2 ** (int(truth["adc_bits"]) - 1) * 1e3
    mean = sum(resid) / len(resid)
    sd_mv = math.sqrt(sum((r - mean) ** 2 for r in resid) / (len(resid) - 1)) * lsb_mv
    expect = 2.1 * math.sqrt(16)  # each sample: the window mean's noise times sqrt(samples)
    assert abs(sd_mv / expect - 1) < 0.1
    assert abs(mean * lsb_mv) < 4 * expect / math.sqrt(len(resid))
    again = _run(stub_binary, "--no-stdin", "--trace-every=1", *args)
    other = _run(stub_binary, "--no-stdin", "--trace-every=1", *args[:-2], "--seed=12",
                 args[-1])
    codes = [row[10] for row in rows]
    assert [float(x.split()[-1]) for x in again.stderr.splitlines() if x[:2] == "T "] == codes
    assert [float(x.split()[-1]) for x in other.stderr.splitlines() if x[:2] == "T "] != codes


# ------------------------------------------------------------------------ pty and life cycle

def test_pty_loopback(stub_root: Path, stub_binary: Path) -> None:
    serial = pytest.importorskip("serial")
    with SimulatedInstrument(SimProfile(), heading_deg=-10.0, seed=4, noise_mv=1.0,
                             root=stub_root) as sim:
        assert sim.port.startswith("/dev/")
        assert sim.truth["heading_deg"] == 350.0 and sim.truth["seed"] == 4
        data = bytes(range(256)) * 2
        with serial.Serial(sim.port, 115200, timeout=5) as link:
            link.write(data)
            got = link.read(len(data))
        assert got == data
        # a second client after the first closed still reaches the core
        with serial.Serial(sim.port, 115200, timeout=5) as link:
            link.write(b"\x00\xa5\x5a\xff")
            assert link.read(4) == b"\x00\xa5\x5a\xff"
        assert sim.running
    assert not sim.running


@pytest.mark.parametrize("how", ["eof", "sigterm"])
def test_exits_on_stdin_eof_and_sigterm(stub_binary: Path, how: str) -> None:
    proc = subprocess.Popen([str(stub_binary)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL)
    try:
        assert proc.stdout is not None and proc.stdin is not None
        first = json.loads(proc.stdout.readline())
        assert Path(first["pty"]).exists()
        if how == "eof":
            proc.stdin.close()
        else:
            proc.terminate()
        assert proc.wait(timeout=10) == 0
        assert proc.stdout.read() == b""  # nothing after the start-up line
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


# ------------------------------------------------------------------------ the real core

@pytest.mark.skipif(not (ROOT / "rtl" / "nsfpga_top.v").exists(), reason="no rtl/nsfpga_top.v")
def test_real_core_answers_on_the_pty() -> None:
    serial = pytest.importorskip("serial")
    protocol = pytest.importorskip("nsfpga.protocol")
    regmap = pytest.importorskip("nsfpga.regmap")
    start = 1234.5
    with SimulatedInstrument(SimProfile(), heading_deg=40.0, seed=2, noise_mv=0.0,
                             step_error_counts=0.0, start_count=start,
                             progress=lambda m: print(m, file=sys.stderr)) as sim:
        with serial.Serial(sim.port, 115200, timeout=0.2) as link:
            addr = regmap.ADDR
            words = {}
            for name in ("ID", "CPR", "ENC_COUNT", "ADC_LAST"):
                for seq in range(20):
                    link.reset_input_buffer()
                    link.write(protocol.encode_read(seq, addr[name], 1))
                    parser, replies = protocol.ReplyParser(), []
                    for _ in range(50):
                        replies += parser.feed(link.read(64))
                        if replies:
                            break
                    if replies and replies[0].ok:
                        words[name] = replies[0].words()[0]
                        break
            assert words["ID"] == regmap.ID_MAGIC
            assert words["CPR"] == sim.truth["cpr"]
            assert words["ENC_COUNT"] == 0  # an incremental encoder: the core counts from reset
            adc = words["ADC_LAST"] - (1 << 32) if words["ADC_LAST"] >> 31 else words["ADC_LAST"]
            truth = sim.truth
            assert adc == round(_gyro_code(truth, 0.0, start, 0.0))
