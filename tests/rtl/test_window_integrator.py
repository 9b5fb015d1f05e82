"""window_integrator against exact Python-int sums (nsfpga.model.integrator).

The testbench plans every clock's inputs ahead (starts, samples with random gaps, tready
with stalls) while stepping a clock-level reference of the protocol, replays them into
the DUT (inputs driven at falling edges, outputs read at falling edges) and compares
every clock. Independently, each accepted record is recomputed from the sample log with
``integrator.window`` (the first N valid samples after the start clock, the tag at the
N-th one).
"""

from __future__ import annotations

import json
import os
import random
from dataclasses import dataclass, field

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, Timer

from hdl_runner import rtl_sources, run_block
from nsfpga.model import integrator as im

PERIOD = 10


@dataclass
class Widths:
    dw: int
    nw: int
    tw: int

    @property
    def sw(self) -> int:
        return im.sum_width(self.dw, self.nw)

    @property
    def qw(self) -> int:
        return im.sumsq_width(self.dw, self.nw)

    @property
    def ymin(self) -> int:
        return -(1 << (self.dw - 1))

    @property
    def ymax(self) -> int:
        return (1 << (self.dw - 1)) - 1


def widths() -> Widths:
    p = json.loads(os.environ["NSFPGA_PARAMS"])
    return Widths(p.get("DW", 24), p.get("NW", 20), p.get("TW", 48))


@dataclass
class In:
    start: int = 0
    n: int = 0
    tag: int = 0
    valid: int = 0
    y: int = 0
    ready: int = 0


@dataclass
class Ref:
    """Clock-level reference of the protocol (one call of edge() per rising edge)."""

    state: str = "idle"
    n: int = 0
    rem: int = 0
    s: int = 0
    q: int = 0
    tag: int = 0
    accepted: list = field(default_factory=list)

    def edge(self, i: In) -> None:
        if self.state == "idle":
            if i.start:
                self.n, self.rem, self.s, self.q = i.n, i.n, 0, 0
                if i.n == 0:
                    self.tag, self.state = i.tag, "out"
                else:
                    self.state = "acq"
        elif self.state == "acq":
            if i.valid:
                self.s += i.y
                self.q += i.y * i.y
                self.rem -= 1
                if self.rem == 0:
                    self.tag, self.state = i.tag, "out"
        elif i.ready:
            self.accepted.append(im.WindowRecord(self.n, self.s, self.q, self.tag))
            self.state = "idle"


def sample(rng: random.Random, w: Widths, mode: str) -> int:
    if mode == "min":
        return w.ymin
    if mode == "max":
        return w.ymax
    r = rng.random()
    if r < 0.15:
        return w.ymin
    if r < 0.3:
        return w.ymax
    if r < 0.4:
        return rng.choice((-1, 0, 1))
    return rng.randrange(w.ymin, w.ymax + 1)


def plan(rng: random.Random, w: Widths, windows: list[int], *, p_valid: float = 0.6,
         p_ready: float = 0.7, stall: int = 0, mode: str = "random",
         p_spurious: float = 0.05) -> tuple[list[In], Ref]:
    """Per-clock inputs running the given window lengths back to back (with idle gaps,
    spurious starts while busy, samples while idle, tready stalls)."""
    ref = Ref()
    clocks: list[In] = []
    todo = list(windows)
    stall_left = 0
    gap = rng.randrange(0, 4)
    while todo or ref.state != "idle":
        i = In(tag=rng.randrange(1 << w.tw), valid=int(rng.random() < p_valid))
        if i.valid:
            i.y = sample(rng, w, mode)
        if ref.state == "idle" and todo:
            if gap == 0:
                i.start, i.n = 1, todo.pop(0)
                gap = rng.randrange(0, 6)
            else:
                gap -= 1
        elif ref.state != "idle" and rng.random() < p_spurious:
            i.start, i.n = 1, rng.randrange(1 << w.nw)           # ignored: busy
        if ref.state == "out" and stall and stall_left == 0 and rng.random() < 0.5:
            stall_left = stall
        if stall_left:
            stall_left -= 1
            i.ready = 0
        else:
            i.ready = int(rng.random() < p_ready)
        ref.edge(i)
        clocks.append(i)
    clocks += [In(ready=1) for _ in range(3)]
    return clocks, ref


def read(dut, w: Widths) -> dict:
    out = {"busy": int(dut.busy.value), "valid": int(dut.m_axis_tvalid.value)}
    if out["valid"]:
        out.update(n=int(dut.m_axis_n.value), s=dut.m_axis_sum.value.to_signed(),
                   q=int(dut.m_axis_sumsq.value), tag=int(dut.m_axis_tag.value))
    return out


async def reset(dut) -> None:
    Clock(dut.clk, PERIOD, unit="ns").start(start_high=False)
    dut.rst.value = 1
    for name in ("start", "n_samples", "tag_in", "s_axis_tvalid", "s_axis_tdata",
                 "m_axis_tready"):
        getattr(dut, name).value = 0
    for _ in range(3):
        await FallingEdge(dut.clk)
    dut.rst.value = 0


async def replay(dut, w: Widths, clocks: list[In]) -> list[im.WindowRecord]:
    """Drive the plan, compare every clock with a fresh reference, return the records
    the DUT handed over (tvalid && tready at a rising edge)."""
    await reset(dut)
    ref = Ref()
    got: list[im.WindowRecord] = []
    prev: dict | None = None
    held = 0
    applied = In()
    ymask = (1 << w.dw) - 1
    for k, i in enumerate(clocks):
        await FallingEdge(dut.clk)
        out = read(dut, w)
        exp_busy = int(ref.state != "idle" or applied.start)
        assert out["busy"] == exp_busy, f"clock {k}: busy {out['busy']}"
        assert out["valid"] == int(ref.state == "out"), f"clock {k}: tvalid {out['valid']}"
        if out["valid"]:
            exp = (ref.n, ref.s, ref.q, ref.tag)
            assert (out["n"], out["s"], out["q"], out["tag"]) == exp, f"clock {k}: {out}"
            if prev is not None and prev["valid"] and not applied.ready:
                assert out == prev, f"clock {k}: record changed while stalled"
                held += 1
        # drive the inputs of rising edge k+1
        dut.start.value = i.start
        dut.n_samples.value = i.n
        dut.tag_in.value = i.tag
        dut.s_axis_tvalid.value = i.valid
        dut.s_axis_tdata.value = i.y & ymask
        dut.m_axis_tready.value = i.ready
        if out["valid"] and i.ready:
            got.append(im.WindowRecord(out["n"], out["s"], out["q"], out["tag"]))
        prev = out
        applied = i
        ref.edge(i)
    dut.start.value = 0
    dut.s_axis_tvalid.value = 0
    replay.held = held
    return got


def from_log(clocks: list[In], w: Widths) -> list[im.WindowRecord]:
    """The records by the definition: after each accepted start, the first N valid samples
    of the following clocks; the tag with the N-th (with the start for N = 0)."""
    recs = []
    k = 0
    idle = True
    while k < len(clocks):
        i = clocks[k]
        if idle and i.start:
            n = i.n
            if n == 0:
                win, tag, last = [], i.tag, k
            else:
                idx = [j for j in range(k + 1, len(clocks)) if clocks[j].valid][:n]
                win, tag, last = [clocks[j].y for j in idx], clocks[idx[-1]].tag, idx[-1]
            recs.append(im.window(win, w.dw, w.nw, tag))
            # busy until the first clock after `last` with tready (the accept), then idle
            k = next(j for j in range(last + 1, len(clocks)) if clocks[j].ready) + 1
            continue
        k += 1
    return recs


@cocotb.test()
async def random_windows(dut) -> None:
    """Random window lengths (0, 1, small, larger), random sample gaps and tready."""
    w = widths()
    rng = random.Random(w.dw * 100 + w.nw)
    nmax = (1 << w.nw) - 1
    lengths = [0, 1, 2, 0, 1, nmax if nmax < 200 else 200] + [
        rng.choice((rng.randrange(1, 8), rng.randrange(1, min(nmax, 120) + 1)))
        for _ in range(40)]
    clocks, ref = plan(rng, w, lengths)
    got = await replay(dut, w, clocks)
    assert got == ref.accepted == from_log(clocks, w)
    assert [r.n for r in got] == lengths


@cocotb.test()
async def backpressure(dut) -> None:
    """tready held low for long stretches: the record stays put, samples and starts in
    the meantime are ignored."""
    w = widths()
    rng = random.Random(3)
    lengths = [rng.randrange(0, 20) for _ in range(15)]
    clocks, ref = plan(rng, w, lengths, p_valid=0.9, p_ready=0.3, stall=40, p_spurious=0.3)
    got = await replay(dut, w, clocks)
    assert got == ref.accepted == from_log(clocks, w)
    assert replay.held > 100


@cocotb.test()
async def full_scale_largest_n(dut) -> None:
    """The largest N at full scale, both signs, plus alternating extremes: no overflow.

    With few samples per window (reduced widths) each clock is checked; with the default
    widths (2^20 - 1 samples) the samples come back to back with no Python per clock."""
    w = widths()
    nmax = (1 << w.nw) - 1
    if nmax <= 1 << 12:
        rng = random.Random(4)
        got_all, exp_all = [], []
        for mode in ("min", "max", "random"):
            clocks, ref = plan(rng, w, [nmax, nmax], p_valid=0.8, mode=mode)
            got = await replay(dut, w, clocks)
            got_all += got
            exp_all += from_log(clocks, w)
            assert got == ref.accepted
        assert got_all == exp_all
        assert got_all[0].sum == nmax * w.ymin and got_all[0].sumsq == nmax * w.ymin ** 2
        assert got_all[2].sum == nmax * w.ymax
        return
    await reset(dut)
    # y = ymin is the worst case of both sums; Icarus takes ~25 s per 2^20 clocks, so
    # the positive side at the largest N runs on Verilator only.
    extremes = (w.ymin, w.ymax) if cocotb.SIM_NAME.lower().startswith("verilator") else (w.ymin,)
    for y in extremes:
        await FallingEdge(dut.clk)
        dut.start.value, dut.n_samples.value, dut.tag_in.value = 1, nmax, 0
        dut.m_axis_tready.value = 0
        await FallingEdge(dut.clk)
        dut.start.value = 0
        dut.s_axis_tvalid.value = 1
        dut.s_axis_tdata.value = y & ((1 << w.dw) - 1)
        dut.tag_in.value = (1 << w.tw) - 1 if y < 0 else 0x123456789ABC
        await Timer(PERIOD * (nmax - 1), unit="ns")
        await FallingEdge(dut.clk)
        assert int(dut.m_axis_tvalid.value) == 0
        await FallingEdge(dut.clk)                     # the N-th sample was taken
        dut.s_axis_tvalid.value = 0
        assert int(dut.m_axis_tvalid.value) == 1
        exp_s, exp_q = nmax * y, nmax * y * y          # im.window without a 1M-long list
        assert int(dut.m_axis_n.value) == nmax
        assert dut.m_axis_sum.value.to_signed() == exp_s
        assert int(dut.m_axis_sumsq.value) == exp_q
        assert int(dut.m_axis_tag.value) == (
            (1 << w.tw) - 1 if y < 0 else 0x123456789ABC)
        dut.m_axis_tready.value = 1
        await FallingEdge(dut.clk)
        dut.m_axis_tready.value = 0
        assert int(dut.busy.value) == 0


@cocotb.test()
async def large_values_default_widths(dut) -> None:
    """Windows of only extreme values, back to back (every clock valid, tready high)."""
    w = widths()
    rng = random.Random(6)
    nmax = (1 << w.nw) - 1
    lengths = [min(nmax, rng.randrange(100, 400)) for _ in range(4)] + [1, 0, 1]
    for mode in ("min", "max"):
        clocks, ref = plan(rng, w, lengths, p_valid=1.0, p_ready=1.0, mode=mode)
        got = await replay(dut, w, clocks)
        assert got == ref.accepted == from_log(clocks, w)


def test_model_widths() -> None:
    """The model's widths hold the extremes for every (DW, NW); SW is the least that
    holds the largest window at full scale."""
    for dw in (8, 16, 24, 32):
        for nw in (1, 6, 20):
            nmax = (1 << nw) - 1
            lo, hi = -(1 << (dw - 1)), (1 << (dw - 1)) - 1
            sw, qw = im.sum_width(dw, nw), im.sumsq_width(dw, nw)
            for y in (lo, hi):
                s, q = nmax * y, nmax * y * y
                assert -(1 << (sw - 1)) <= s < 1 << (sw - 1) and 0 <= q < 1 << qw
            assert nmax * lo < -(1 << (sw - 2)) or nw == 1   # SW - 1 bits would not do
            # (QW is one bit more than the sum of squares needs: it fits in QW - 1.)
            assert nmax * lo * lo < 1 << (qw - 1)
    r = im.window([-128, 127, 0], 8, 6, tag=5)
    assert (r.n, r.sum, r.sumsq, r.tag) == (3, -1, 128 * 128 + 127 * 127, 5)
    with pytest.raises(ValueError):
        im.window([128], 8, 6)
    assert im.to_signed(im.to_unsigned(-5, 12), 12) == -5


PARAMS = [{}, {"DW": 8, "NW": 6, "TW": 8}, {"DW": 16, "NW": 10, "TW": 16}]


@pytest.mark.parametrize("params", PARAMS, ids=["default", "dw8nw6", "dw16nw10"])
def test_window_integrator(sim: str, params: dict) -> None:
    run_block(sim, "window_integrator", rtl_sources("window_integrator"),
              test_module="test_window_integrator", parameters=params)
