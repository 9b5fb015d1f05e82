# SPDX-License-Identifier: Apache-2.0
"""The seek procedure on the device: configure the core for a plan, start it, collect every
position's record until the seek ends, read the on-chip results; and the BP network's uses
on chip (the records' residuals, the heading sweep).

The same code runs against a real serial port and against the simulated instrument (a
Verilated build of our RTL behind a pseudo-terminal). Records are written to CSV as they
arrive, so a seek that is cut off keeps everything received up to that point. Fitting and
reporting are above this layer (:mod:`nsfpga.api`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from nsfpga.driver import regfields
from nsfpga.driver.device import Accumulated, Device, DeviceInfo, Record
from nsfpga.errors import DeviceError
from nsfpga.io.records import RecordWriter
from nsfpga.model import accumulator, bp
from nsfpga.model.cordic import gain
from nsfpga.options import SeekPlan
from nsfpga.sim.instrument import SimProfile

STATUS_DONE = regfields.bit("STATUS", "DONE")
STATUS_TIMEOUT = regfields.bit("STATUS", "TIMEOUT")
STATUS_ABORTED = regfields.bit("STATUS", "ABORTED")
STATUS_HEADING_VALID = regfields.bit("STATUS", "HEADING_VALID")
CTRL_START = regfields.bit("CTRL", "START")
CTRL_ABORT = regfields.bit("CTRL", "ABORT")
CTRL_FIFO_CLEAR = regfields.bit("CTRL", "FIFO_CLEAR")
FLAG_RESIDUAL = regfields.bit("REC_0", "FLAG_RESIDUAL")
ENC_FILTER_S = 100e-9  # encoder glitch filter on the real instrument


FLAG_NAMES = {regfields.bit("REC_0", f.name): f.name.removeprefix("FLAG_").lower()
              for f in regfields.REGISTERS["REC_0"].fields
              if f.value == "record.flags" and f.width == 1}


def describe_flags(flags: int) -> str:
    """A record's flag bits by name, e.g. 'moved,saturated'."""
    names = [name for mask, name in FLAG_NAMES.items() if flags & mask]
    rest = flags & ~sum(FLAG_NAMES)
    return ",".join(names + ([f"0x{rest:x}"] if rest else []))


@dataclass(frozen=True)
class Timing:
    """Seek timing in the instrument's own units (clocks and samples)."""

    settle_clks: int
    window_samples: int
    step_half_clks: int
    stable_clks: int
    index_timeout_clks: int
    position_wall_s: float  # how long the host waits for one record before giving up
    enc_filter_clks: int = 0
    adc_limit: int = 0  # 0: no out-of-range check (the limit is full scale)


@dataclass
class Acquisition:
    """What one seek on the device gave: its records, how it ended, the on-chip headings."""

    records: list[Record] = field(default_factory=list)
    complete: bool = False
    reason: str = ""
    onchip_heading_deg: float | None = None
    onchip_exact_heading_deg: float | None = None


def step_registers(cpr: int, positions: int) -> tuple[int, int]:
    """CPR / n as an integer part and a 32-bit fraction (rounded to nearest)."""
    whole, rest = divmod(cpr, positions)
    frac = (rest * 2**32 * 2 + positions) // (2 * positions)
    if frac == 2**32:
        whole, frac = whole + 1, 0
    return whole, frac


def configure(dev: Device, info: DeviceInfo, positions: int, timing: Timing) -> None:
    step_int, step_frac = step_registers(info.cpr, positions)
    dev.write_checked((
        ("NPOS", positions),
        ("STEP_INT", step_int),
        ("STEP_FRAC", step_frac),
        ("SETTLE_CLKS", timing.settle_clks),
        ("WINDOW_N", timing.window_samples),
        ("STEP_HALF", timing.step_half_clks),
        ("STABLE_CLKS", timing.stable_clks),
        ("INDEX_TIMEOUT", timing.index_timeout_clks),
        ("ENC_FILTER", timing.enc_filter_clks),
        ("ADC_LIMIT", timing.adc_limit or 2 ** (info.sample_width - 1) - 1),
    ))


def run_seek(dev: Device, info: DeviceInfo, positions: int, timing: Timing,
             writer: RecordWriter, progress: Callable[[str], None]) -> Acquisition:
    """Start a seek and collect its records until it ends or stops answering."""
    result = Acquisition()
    dev.write_reg("CTRL", CTRL_FIFO_CLEAR)
    dev.write_reg("CTRL", CTRL_START)
    last = time.monotonic()
    try:
        while len(result.records) < positions:
            rec = dev.pop_record()
            if rec is None:
                status = dev.status()
                if status & (STATUS_TIMEOUT | STATUS_ABORTED):
                    why = "a position was not reached in time (index timeout)" \
                        if status & STATUS_TIMEOUT else "the seek was aborted"
                    result.reason = why
                    return result
                if time.monotonic() - last > timing.position_wall_s:
                    result.reason = (f"no record for {timing.position_wall_s:.0f} s: "
                                     "the device stopped measuring")
                    return result
                time.sleep(0.002)
                continue
            last = time.monotonic()
            if rec.index != len(result.records):
                result.reason = f"record {rec.index} arrived where {len(result.records)} was due"
                return result
            result.records.append(rec)
            writer.write(rec.index, rec.encoder, rec.n, rec.sum_y, rec.sum_y2, rec.flags,
                         spread=rec.spread, y_min=rec.y_min, y_max=rec.y_max,
                         saturated=rec.saturated, out_of_range=rec.out_of_range,
                         tstamp=rec.tstamp,
                         residual=rec.residual if rec.flags & FLAG_RESIDUAL else None)
            volts = rec.sum_y / rec.n * info.lsb_v if rec.n else math.nan
            progress(f"position {rec.index + 1:4d}/{positions}  encoder {rec.encoder:7d}"
                     f" (spread {rec.spread})  gyro {volts:+.6f} V"
                     + (f"  flags {describe_flags(rec.flags)}" if rec.flags else ""))
        deadline = time.monotonic() + 2.0
        while not dev.status() & STATUS_HEADING_VALID:
            if time.monotonic() > deadline:
                result.reason = "the on-chip heading did not become valid"
                return result
            time.sleep(0.002)
        acc = dev.accumulated()
        result.onchip_heading_deg = acc.heading_deg
        result.onchip_exact_heading_deg = exact_heading_deg(acc, info)
        result.complete = True
        return result
    except DeviceError as exc:
        result.reason = str(exc)
        return result
    except KeyboardInterrupt:
        try:
            dev.write_reg("CTRL", CTRL_ABORT)
        except DeviceError:
            pass
        raise


def exact_heading_deg(acc: Accumulated, info: DeviceInfo) -> float | None:
    """The heading of the exact least-squares fit (bias + fundamental) solved on the host
    from the sums the accumulator built on chip, at the actual encoder angles."""
    if acc.stats is None or acc.n < 4:
        return None
    res = dict(acc.stats, n=acc.n, acc_x=acc.x, acc_y=acc.y)
    try:
        fit = accumulator.fit(res, g=info.guard_bits, u=info.unit_exp, iters=info.iterations,
                              sw=info.sum_width, second_harmonic=False)
    except ZeroDivisionError:
        return None
    return math.degrees(fit["heading"]) % 360.0


BP_GRID_LOG2 = 12  # the on-chip sweep's grid: 4096 angles, as the host's float64 BP heading


def record_residuals(records: list[Record], info: DeviceInfo,
                     fmt: bp.BpFormat) -> dict[str, Any]:
    """The residuals the core computed for each record against the network it held."""
    with_res = [r for r in records if r.flags & FLAG_RESIDUAL and r.n > 0]
    if not with_res:
        return {"bp_record_residuals": 0}
    mean_v = np.array([r.residual / (r.n * 2.0 ** fmt.fo) * info.lsb_v for r in with_res])
    return {"bp_record_residuals": len(with_res),
            "bp_record_residual_sum_v": float(mean_v.sum()),
            "bp_record_residual_std_v": float(np.std(mean_v, ddof=1)) if mean_v.size > 1
            else 0.0}


def onchip_bp(dev: Device, info: DeviceInfo, qnet: bp.QuantNet,
              grid_log2: int = BP_GRID_LOG2) -> dict[str, Any]:
    """Load the network, sweep it on chip and read the BP heading, amplitude and peak.

    The results are checked against the bit-exact models (``bp_onchip_matches_model``);
    the peak is the grid's largest output refined by a parabola through its neighbours,
    evaluated on chip.
    """
    dev.load_weights(qnet)
    got = dev.bp_sweep(grid_log2)
    acc = got["acc"]
    model = bp.sweep(qnet, grid_log2)
    want = accumulator.accumulate(model["angles"], model["y"], sw=info.sum_width,
                                  g=info.guard_bits, pw=info.position_bits,
                                  iters=info.iterations, u=info.unit_exp, zw=info.angle_bits,
                                  stats=False)
    m = 1 << grid_log2
    k2 = gain(info.iterations) ** 2
    amp_lsb = 2.0 * acc.magnitude / (k2 * 2.0 ** info.guard_bits * m) / 2.0 ** qnet.fmt.fo
    step = 1 << (32 - grid_log2)
    y0 = got["peak_y"]
    ym, _ = dev.bp_eval((got["peak_angle"] - step) % 2**32)
    yp, _ = dev.bp_eval((got["peak_angle"] + step) % 2**32)
    den = ym - 2 * y0 + yp
    frac = 0.5 * (ym - yp) / den if den < 0 else 0.0
    peak_deg = ((got["peak_angle"] + frac * step) * 360.0 / 2**32) % 360.0
    return {
        "bp_onchip_heading_deg": acc.heading_deg,
        "bp_onchip_amplitude_v": amp_lsb * info.lsb_v,
        "bp_onchip_peak_deg": peak_deg,
        "bp_onchip_grid": m,
        "bp_onchip_saturated": got["saturated"],
        "bp_onchip_matches_model": bool(
            acc.heading_raw == want["heading"] and acc.magnitude == want["magnitude"]
            and got["peak_angle"] == model["peak_angle"] and y0 == model["peak_y"]),
    }


def sim_timing(profile: SimProfile, info: DeviceInfo, positions: int) -> Timing:
    """The simulated instrument's compressed timing for a seek of ``positions``."""
    counts = math.ceil(info.cpr / positions)
    steps = math.ceil(counts / profile.counts_per_step) + 1
    move = steps * 2 * profile.step_half_clks
    return Timing(
        settle_clks=profile.settle_clks,
        window_samples=profile.window_samples,
        step_half_clks=profile.step_half_clks,
        stable_clks=profile.stable_clks,
        index_timeout_clks=4 * move + 10 * profile.stable_clks + 10_000,
        position_wall_s=30.0,
        enc_filter_clks=2,
    )


def instrument_timing(plan: SeekPlan, info: DeviceInfo) -> Timing:
    """The plan's seconds in the core's clocks (the real instrument's timing)."""
    clk = info.clk_hz
    return Timing(
        settle_clks=round(plan.settle_s * clk),
        window_samples=plan.window_samples,
        step_half_clks=max(1, round(plan.step_half_us * 1e-6 * clk)),
        stable_clks=max(1, min(0xFFFF, round(1e-3 * clk))),
        index_timeout_clks=min(2**32 - 1, round(plan.index_timeout_s * clk)),
        position_wall_s=plan.settle_s + plan.index_timeout_s + 10.0,
        enc_filter_clks=max(1, min(255, round(ENC_FILTER_S * clk))),
    )
