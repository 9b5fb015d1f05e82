# SPDX-License-Identifier: Apache-2.0
"""window_integrator against exact Python-int records (nsfpga.model.integrator).

The testbench plans every clock's inputs ahead (starts, samples with random gaps, the
saturated flag, the out-of-range limit, a moving encoder count, tready with stalls) while
stepping a clock-level reference of the protocol, replays them into the DUT (inputs
driven at falling edges, outputs read at falling edges) and compares every clock.
Independently, each accepted record is recomputed from the clock log with
``integrator.instrument_window`` (the first N valid samples after the start clock, the
tag at the N-th one, the limit and, for N = 0, the count at the start, the time stamp
counted from the log's valid beats). tests/tb.py's StreamMonitor checks the hold rule on
m_axis (a stalled record stays put) and that our s_axis source never carries X.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.triggers import FallingEdge, ReadOnly, Timer
from tb import StreamMonitor, param, params, reset, start_clock

from hdl_runner import rtl_sources, run_block
from nsfpga.model import integrator as im

PERIOD = 10


@dataclass
class Widths:
    dw: int
    nw: int
    tw: int
    cpr: int
    tsw: int

    @property
    def sw(self) -> int:
        return im.sum_width(self.dw, self.nw)

    @property
    def qw(self) -> int:
        return im.sumsq_width(self.dw, self.nw)

    @property
    def cw(self) -> int:
        return im.count_width(self.cpr)

    @property
    def ymin(self) -> int:
        return -(1 << (self.dw - 1))

    @property
    def ymax(self) -> int:
        return (1 << (self.dw - 1)) - 1

    def special_limits(self) -> list[int]:
        """0, 1, the largest limit, and those around the largest positive sample."""
        h = 1 << (self.dw - 1)
        return [0, 1, h - 2, h - 1, h, (1 << self.dw) - 1]


def widths(dut) -> Widths:
    p = params(dut, "DW", "NW", "TW", "CPR", "TSW")
    return Widths(p["DW"], p["NW"], p["TW"], p["CPR"], p["TSW"])


@dataclass
class In:
    start: int = 0
    n: int = 0
    tag: int = 0
    limit: int = 0
    valid: int = 0
    y: int = 0
    user: int = 0
    enc: int = 0
    ready: int = 0


SQ_LAT = 2     # the y^2 pipeline: the record comes SQ_LAT clocks after the last sample


@dataclass
class Ref:
    """Clock-level reference of the protocol (one call of edge() per rising edge)."""

    w: Widths
    state: str = "idle"
    fin: int = 0                    # clocks left in "fin" (the y^2 pipeline draining)
    n: int = 0
    rem: int = 0
    tag: int = 0
    limit: int = 0
    tsc: int = 0                    # valid beats so far
    t_start: int = 0
    t_first: int = 0
    c_start: int = 0
    c_first: int | None = None      # encoder count with sample 0 of the current window
    ys: list = field(default_factory=list)
    sats: list = field(default_factory=list)
    cs: list = field(default_factory=list)
    rec: im.InstrumentRecord | None = None
    accepted: list = field(default_factory=list)

    def _finish(self) -> None:
        w = self.w
        t = self.t_start if self.n == 0 else self.t_first
        self.rec = im.instrument_window(
            self.ys, self.sats, self.cs, limit=self.limit, cpr=w.cpr, tstamp=t,
            count_at_start=self.c_start, dw=w.dw, nw=w.nw, tsw=w.tsw, tag=self.tag)
        self.state = "out"

    def edge(self, i: In) -> None:
        if self.state == "idle":
            if i.start:
                self.n, self.rem, self.limit = i.n, i.n, i.limit
                self.t_start, self.c_start, self.c_first = self.tsc, i.enc, None
                self.ys, self.sats, self.cs = [], [], []
                if i.n == 0:
                    self.tag = i.tag
                    self._finish()
                else:
                    self.state = "acq"
        elif self.state == "acq":
            if i.valid:
                if not self.ys:
                    self.t_first, self.c_first = self.tsc, i.enc
                self.ys.append(i.y)
                self.sats.append(i.user)
                self.cs.append(i.enc)
                self.rem -= 1
                if self.rem == 0:
                    self.tag = i.tag
                    self._finish()
                    self.state, self.fin = "fin", SQ_LAT
        elif self.state == "fin":
            self.fin -= 1
            if self.fin == 0:
                self.state = "out"
        elif i.ready:
            self.accepted.append(self.rec)
            self.state = "idle"
        self.tsc += i.valid


class Encoder:
    """A turntable's encoder count, clock by clock: rest, +-1 jitter, steady moves both
    ways, fast moves, random jumps, dances around the wrap 0 / CPR-1 and, while a window
    is open, jumps to the edges of d = +-CPR/2 relative to its first count."""

    KINDS = ("rest", "jitter", "move", "fast", "jump", "wrap", "edge")

    def __init__(self, rng: random.Random, cpr: int, weights: tuple = (3, 3, 3, 1, 1, 3, 1)):
        self.rng, self.cpr, self.weights = rng, cpr, weights
        self.p = rng.choice((0, cpr - 1, rng.randrange(cpr)))
        self.kind, self.left, self.v = "rest", 0, 0

    def next(self, c_first: int | None) -> int:
        rng, cpr = self.rng, self.cpr
        if self.left == 0:
            self.kind = rng.choices(self.KINDS, self.weights)[0]
            self.left = rng.randrange(1, 40)
            self.v = rng.choice((-1, 1)) * rng.randrange(1, 4)
            if self.kind == "fast":
                self.v = rng.randrange(-max(1, cpr // 6), max(1, cpr // 6) + 1)
            if self.kind == "wrap":
                self.p = rng.choice((0, 1, cpr - 1, cpr - 2))
        self.left -= 1
        k = self.kind
        if k == "jitter" or k == "wrap":
            self.p += rng.choice((-1, 0, 1))
        elif k in ("move", "fast"):
            self.p += self.v
        elif k == "jump" and rng.random() < 0.2:
            self.p = rng.randrange(cpr)
        elif k == "edge" and c_first is not None and rng.random() < 0.5:
            h, hh = cpr // 2, (cpr + 1) // 2
            self.p = c_first + rng.choice((h, h + 1, hh, -h, -hh, -h + 1, -hh + 1))
        self.p %= cpr
        return self.p


class Limits:
    """The cfg_limit input: special values and random ones, changing now and then (also
    inside windows, where the RTL must keep the one latched at the start)."""

    def __init__(self, rng: random.Random, w: Widths, p_change: float = 0.05):
        self.rng, self.w, self.p_change = rng, w, p_change
        self.value = 0

    def next(self) -> int:
        rng, w = self.rng, self.w
        if rng.random() < self.p_change:
            r = rng.random()
            if r < 0.5:
                self.value = rng.choice(w.special_limits())
            elif r < 0.75:
                self.value = rng.randrange(1 << w.dw)
            else:
                self.value = rng.randrange(min(1 << w.dw, 64))
        return self.value


def sample(rng: random.Random, w: Widths, mode: str, limit: int) -> int:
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
    if r < 0.55:       # on and just past the limit, both signs
        y = rng.choice((limit, limit + 1, -limit, -limit - 1))
        return max(w.ymin, min(w.ymax, y))
    return rng.randrange(w.ymin, w.ymax + 1)


def plan(rng: random.Random, w: Widths, windows: list[int], *, p_valid: float = 0.6,
         p_ready: float = 0.7, stall: int = 0, mode: str = "random",
         p_spurious: float = 0.05, p_sat: float = 0.25, gap_max: int = 6,
         enc: Encoder | None = None, limits: Limits | list[int] | None = None,
         ) -> tuple[list[In], Ref]:
    """Per-clock inputs running the given window lengths back to back (with idle gaps,
    spurious starts while busy, samples while idle, tready stalls). ``limits`` may be a
    list: the limit in force at each window's start, one per window."""
    ref = Ref(w)
    enc = enc or Encoder(rng, w.cpr)
    lim_list = list(limits) if isinstance(limits, list) else None
    lim_gen = limits if isinstance(limits, Limits) else Limits(rng, w)
    clocks: list[In] = []
    todo = list(windows)
    stall_left = 0
    gap = rng.randrange(0, 4)
    while todo or ref.state != "idle":
        i = In(tag=rng.randrange(1 << w.tw), valid=int(rng.random() < p_valid),
               enc=enc.next(ref.c_first if ref.state == "acq" else None),
               limit=lim_gen.next())
        if ref.state == "idle" and todo:
            if gap == 0:
                i.start, i.n = 1, todo.pop(0)
                if lim_list is not None:
                    i.limit = lim_list.pop(0)
                gap = rng.randrange(0, gap_max)
            else:
                gap -= 1
        elif ref.state != "idle" and rng.random() < p_spurious:
            i.start, i.n = 1, rng.randrange(1 << w.nw)           # ignored: busy
        if i.valid:
            i.y = sample(rng, w, mode, ref.limit if ref.state == "acq" else i.limit)
            i.user = int(rng.random() < p_sat)
        if ref.state == "out" and stall and stall_left == 0 and rng.random() < 0.5:
            stall_left = stall
        if stall_left:
            stall_left -= 1
            i.ready = 0
        else:
            i.ready = int(rng.random() < p_ready)
        ref.edge(i)
        clocks.append(i)
    clocks += [In(ready=1, enc=enc.next(None)) for _ in range(3)]
    return clocks, ref


FIELDS = ("n", "sum", "sumsq", "tag", "min", "max", "sat", "oor", "tstamp", "count",
          "spread")


def read(dut) -> dict:
    out = {"busy": int(dut.busy.value), "valid": int(dut.m_axis_tvalid.value)}
    if out["valid"]:
        out["rec"] = im.InstrumentRecord(
            n=int(dut.m_axis_nsamp.value), sum=dut.m_axis_sum.value.to_signed(),
            sumsq=int(dut.m_axis_sumsq.value), tag=int(dut.m_axis_tag.value),
            min=dut.m_axis_min.value.to_signed(), max=dut.m_axis_max.value.to_signed(),
            sat=int(dut.m_axis_sat.value), oor=int(dut.m_axis_oor.value),
            tstamp=int(dut.m_axis_tstamp.value), count=int(dut.m_axis_count.value),
            spread=int(dut.m_axis_spread.value))
    return out


INPUTS = ("start", "n_samples", "cfg_nwin", "tag_in", "cfg_limit", "stop", "s_axis_tvalid",
          "s_axis_tdata", "s_axis_tuser", "enc_count", "m_axis_tready")


async def start(dut, monitors: bool = True, nwin: int = 1) -> StreamMonitor | None:
    """Clock, reset and (unless told not to) the monitors; returns the m_axis one. The
    single-window tests run with cfg_nwin = ``nwin`` (1: one window per start)."""
    start_clock(dut, PERIOD)
    await reset(dut, 3, init={name: 0 for name in INPUTS} | {"cfg_nwin": nwin})
    if not monitors:
        return None
    StreamMonitor(dut, "s_axis")
    return StreamMonitor(dut, "m_axis")


def diff_fields(a: im.InstrumentRecord, b: im.InstrumentRecord) -> str:
    return ", ".join(f"{f}: {getattr(a, f)} != {getattr(b, f)}" for f in FIELDS
                     if getattr(a, f) != getattr(b, f))


async def replay(dut, w: Widths, clocks: list[In]) -> list[im.InstrumentRecord]:
    """Drive the plan, compare every clock with a fresh reference, return the records
    the DUT handed over (tvalid && tready at a rising edge)."""
    out_mon = await start(dut)
    ref = Ref(w)
    got: list[im.InstrumentRecord] = []
    applied = In()
    ymask = (1 << w.dw) - 1
    for k, i in enumerate(clocks):
        await FallingEdge(dut.clk)
        out = read(dut)
        exp_busy = int(ref.state != "idle" or applied.start)
        assert out["busy"] == exp_busy, f"clock {k}: busy {out['busy']}"
        assert out["valid"] == int(ref.state == "out"), f"clock {k}: tvalid {out['valid']}"
        if out["valid"]:
            assert out["rec"] == ref.rec, f"clock {k}: {diff_fields(out['rec'], ref.rec)}"
            assert int(dut.m_axis_gap.value) == 0, f"clock {k}: gap with one window"
        # drive the inputs of rising edge k+1
        dut.start.value = i.start
        dut.n_samples.value = i.n
        dut.tag_in.value = i.tag
        dut.cfg_limit.value = i.limit
        dut.s_axis_tvalid.value = i.valid
        dut.s_axis_tdata.value = i.y & ymask
        dut.s_axis_tuser.value = i.user
        dut.enc_count.value = i.enc
        dut.m_axis_tready.value = i.ready
        if out["valid"] and i.ready:
            got.append(out["rec"])
        applied = i
        ref.edge(i)
    dut.start.value = 0
    dut.s_axis_tvalid.value = 0
    replay.held = out_mon.stalls
    return got


@dataclass
class Window:
    """One window as the log shows it (for coverage checks)."""

    n: int
    ys: list
    sats: list
    cs: list
    limit: int
    c_start: int
    t: int          # valid beats before the first sample (before the start for N = 0)


def from_log(clocks: list[In], w: Widths) -> tuple[list[im.InstrumentRecord], list[Window]]:
    """The records by the definition: after each accepted start, the first N valid samples
    of the following clocks; the tag with the N-th (with the start for N = 0); the time
    stamp the number of valid beats before the first sample (before the start, N = 0)."""
    beats = [0]
    for i in clocks:
        beats.append(beats[-1] + i.valid)
    recs, wins = [], []
    k = 0
    idle = True
    while k < len(clocks):
        i = clocks[k]
        if idle and i.start:
            n = i.n
            if n == 0:
                idx, tag, last, t = [], i.tag, k, beats[k]
            else:
                idx = [j for j in range(k + 1, len(clocks)) if clocks[j].valid][:n]
                tag, last, t = clocks[idx[-1]].tag, idx[-1], beats[idx[0]]
            win = Window(n, [clocks[j].y for j in idx], [clocks[j].user for j in idx],
                         [clocks[j].enc for j in idx], i.limit, i.enc, t)
            recs.append(im.instrument_window(
                win.ys, win.sats, win.cs, limit=win.limit, cpr=w.cpr, tstamp=t,
                count_at_start=win.c_start, dw=w.dw, nw=w.nw, tsw=w.tsw, tag=tag))
            wins.append(win)
            # busy until the first clock with tready once the record is out (SQ_LAT clocks
            # after the last sample, at once for N = 0): the accept; then idle
            first_out = last + 1 + (SQ_LAT if n else 0)
            k = next(j for j in range(first_out, len(clocks)) if clocks[j].ready) + 1
            continue
        k += 1
    return recs, wins


async def run_plan(dut, w: Widths, clocks: list[In], ref: Ref) -> tuple[list, list]:
    got = await replay(dut, w, clocks)
    exp, wins = from_log(clocks, w)
    assert got == ref.accepted
    for g, e in zip(got, exp, strict=True):
        assert g == e, diff_fields(g, e)
    return got, wins


@cocotb.test()
async def random_windows(dut) -> None:
    """Random window lengths (0, 1, small, larger), random sample gaps, flags, limits,
    encoder motion and tready."""
    w = widths(dut)
    rng = random.Random(w.dw * 100 + w.nw)
    nmax = (1 << w.nw) - 1
    lengths = [0, 1, 2, 0, 1, nmax if nmax < 200 else 200] + [
        rng.choice((rng.randrange(1, 8), rng.randrange(1, min(nmax, 120) + 1)))
        for _ in range(40)]
    clocks, ref = plan(rng, w, lengths)
    got, _ = await run_plan(dut, w, clocks, ref)
    assert [r.n for r in got] == lengths
    assert any(r.sat for r in got) and any(r.oor for r in got)
    assert any(r.spread for r in got)


@cocotb.test()
async def backpressure(dut) -> None:
    """tready held low for long stretches: the record stays put, samples, starts, limit
    and encoder changes in the meantime are ignored."""
    w = widths(dut)
    rng = random.Random(3)
    nmax = (1 << w.nw) - 1
    lengths = [rng.randrange(0, min(nmax, 19) + 1) for _ in range(15)]
    clocks, ref = plan(rng, w, lengths, p_valid=0.9, p_ready=0.3, stall=40, p_spurious=0.3,
                       limits=Limits(rng, w, p_change=0.3))
    await run_plan(dut, w, clocks, ref)
    assert replay.held > 100


@cocotb.test()
async def flags_and_limits(dut) -> None:
    """min/max/sat/oor: every special limit (0, 1, around 2^(DW-1), the largest) and random
    ones, each held for several windows, random saturated flags, samples at the limit."""
    w = widths(dut)
    rng = random.Random(11)
    nmax = (1 << w.nw) - 1
    lims = [x for x in w.special_limits() for _ in range(3)]
    lims += [rng.randrange(1 << w.dw) for _ in range(6)] + [rng.randrange(16) for _ in range(6)]
    lengths = [rng.randrange(1, min(nmax, 30) + 1) for _ in lims]
    lengths[::7] = [1] * len(lengths[::7])
    for p_sat in (0.0, 0.3, 1.0):
        clocks, ref = plan(rng, w, lengths, p_valid=0.8, limits=list(lims),
                           p_sat=p_sat, p_spurious=0.1)
        got, wins = await run_plan(dut, w, clocks, ref)
        assert [r.n for r in got] == lengths
        for r, win in zip(got, wins, strict=True):
            a = np.array(win.ys, dtype=np.int64)
            # the model against a second statement of the definitions (numpy)
            assert r.min == a.min() and r.max == a.max()
            assert r.oor == int(np.count_nonzero(np.abs(a) > win.limit))
            assert r.sat == int(np.count_nonzero(win.sats))
            if win.limit == w.ymax:
                assert r.oor == int(np.count_nonzero(a == w.ymin))
            if win.limit > w.ymax:
                assert r.oor == 0
        if p_sat == 1.0:
            assert all(r.sat == r.n for r in got)
        if p_sat == 0.0:
            assert all(r.sat == 0 for r in got)
    hl = 1 << (w.dw - 1)
    assert any(r.oor for r, win in zip(got, wins, strict=True) if win.limit == hl - 1)
    assert all(r.oor == 0 for r, win in zip(got, wins, strict=True) if win.limit >= hl)
    assert any(r.oor == r.n for r, win in zip(got, wins, strict=True) if win.limit == 0)


@cocotb.test()
async def encoder_centre_and_spread(dut) -> None:
    """Centre count and spread with a count that moves inside the window: wraps through
    0 and CPR-1 both ways, jumps to d = +-CPR/2, fast moves, a turntable at rest."""
    w = widths(dut)
    rng = random.Random(17)
    nmax = (1 << w.nw) - 1
    lengths = [0, 1, 2, 3, 4, 5] + [rng.randrange(1, min(nmax, 60) + 1) for _ in range(40)]
    enc = Encoder(rng, w.cpr, weights=(1, 2, 2, 1, 1, 4, 3))
    clocks, ref = plan(rng, w, lengths, p_valid=0.7, enc=enc)
    got, wins = await run_plan(dut, w, clocks, ref)
    h, hh = w.cpr // 2, (w.cpr + 1) // 2
    wrapped = edge_hi = edge_lo = 0
    for r, win in zip(got, wins, strict=True):
        if win.n:
            assert r.count == win.cs[win.n // 2]
            ds = [(c - win.cs[0]) % w.cpr for c in win.cs]
            ds = [d - w.cpr if d > w.cpr / 2 else d for d in ds]   # float half: (-CPR/2, CPR/2]
            assert r.spread == max(ds) - min(ds)
            near0 = [c for c in win.cs if c <= w.cpr // 8]
            nearc = [c for c in win.cs if c >= w.cpr - 1 - w.cpr // 8]
            wrapped += bool(near0 and nearc and r.spread < w.cpr // 4)
            edge_hi += h in ds
            edge_lo += (-hh + 1) in ds
        else:
            assert r.count == win.c_start and r.spread == 0
    assert (wrapped >= 3 or w.cpr < 64) and edge_hi and edge_lo
    # at rest: spread 0, the count the resting one
    enc = Encoder(rng, w.cpr, weights=(1, 0, 0, 0, 0, 0, 0))
    clocks, ref = plan(rng, w, [rng.randrange(1, min(nmax, 50) + 1) for _ in range(5)],
                       enc=enc)
    got, _ = await run_plan(dut, w, clocks, ref)
    assert all(r.spread == 0 and r.count == clocks[0].enc for r in got)


@cocotb.test()
async def timestamps(dut) -> None:
    """Time stamps over many windows with samples (and long gaps) between them; the
    counter counts every beat, acquiring or not, and wraps at 2^TSW."""
    w = widths(dut)
    rng = random.Random(23)
    nmax = (1 << w.nw) - 1
    lengths = [rng.choice((0, 1, rng.randrange(1, min(nmax, 12) + 1))) for _ in range(40)]
    clocks, ref = plan(rng, w, lengths, p_valid=0.85, p_ready=0.8, gap_max=60)
    got, wins = await run_plan(dut, w, clocks, ref)
    # unwrapping the stamps (steps below 2^TSW) gives the beat counts of the log
    steps = [(b.tstamp - a.tstamp) % (1 << w.tsw) for a, b in zip(got, got[1:], strict=False)]
    t = wins[0].t
    for win, s in zip(wins[1:], steps, strict=True):
        t += s
        assert (win.t - t) % (1 << w.tsw) == 0
        t = win.t
    assert all(b.t >= a.t for a, b in zip(wins, wins[1:], strict=False))
    assert any(b.t > a.t for a, b in zip(wins, wins[1:], strict=False) if a.n == 0 and b.n)
    if w.tsw < 16:
        assert wins[-1].t >= 2 << w.tsw, "the stamp did not wrap twice"


@cocotb.test()
async def short_windows(dut) -> None:
    """N = 0 and N = 1 in long runs (back to back and with gaps)."""
    w = widths(dut)
    rng = random.Random(29)
    lengths = [rng.choice((0, 1)) for _ in range(60)] + [0, 0, 1, 1, 0, 1]
    for p_valid in (1.0, 0.4):
        clocks, ref = plan(rng, w, lengths, p_valid=p_valid, p_ready=0.9, gap_max=3)
        got, wins = await run_plan(dut, w, clocks, ref)
        for r, win in zip(got, wins, strict=True):
            if r.n == 0:
                assert (r.min, r.max, r.sat, r.oor, r.spread) == (w.ymax, w.ymin, 0, 0, 0)
                assert r.count == win.c_start
            else:
                assert r.min == r.max == win.ys[0] and r.spread == 0
                assert r.count == win.cs[0] and r.sat == win.sats[0]


@cocotb.test()
async def full_scale_largest_n(dut) -> None:
    """The largest N at full scale, both signs, plus alternating extremes: no overflow
    (sums, and the sat / oor counts at N with every sample flagged and limit 0).

    With few samples per window (reduced widths) each clock is checked; with the default
    widths (2^20 - 1 samples) the samples come back to back with no Python per clock."""
    w = widths(dut)
    nmax = (1 << w.nw) - 1
    if nmax <= 1 << 12:
        rng = random.Random(4)
        got_all = []
        for mode in ("min", "max", "random"):
            clocks, ref = plan(rng, w, [nmax, nmax], p_valid=0.8, mode=mode, p_sat=1.0,
                               limits=[0, 0])
            got, _ = await run_plan(dut, w, clocks, ref)
            got_all += got
        assert got_all[0].sum == nmax * w.ymin and got_all[0].sumsq == nmax * w.ymin ** 2
        assert got_all[2].sum == nmax * w.ymax
        assert all(r.sat == nmax for r in got_all)
        assert all(r.oor == nmax for r in got_all[:4])
        return
    await start(dut, monitors=False)   # (per-clock monitors would cost ~2^21 callbacks)
    # y = ymin is the worst case of both sums; Icarus takes ~25 s per 2^20 clocks, so
    # the positive side at the largest N runs on Verilator only.
    extremes = (w.ymin, w.ymax) if cocotb.SIM_NAME.lower().startswith("verilator") else (w.ymin,)
    for k, y in enumerate(extremes):
        c = w.cpr - 1 if y < 0 else 0
        await FallingEdge(dut.clk)
        dut.start.value, dut.n_samples.value, dut.tag_in.value = 1, nmax, 0
        dut.cfg_limit.value = 0
        dut.enc_count.value = c
        dut.m_axis_tready.value = 0
        await FallingEdge(dut.clk)
        dut.start.value = 0
        dut.cfg_limit.value = (1 << w.dw) - 1          # latched at the start: no effect
        dut.s_axis_tvalid.value = 1
        dut.s_axis_tdata.value = y & ((1 << w.dw) - 1)
        dut.s_axis_tuser.value = 1
        dut.tag_in.value = (1 << w.tw) - 1 if y < 0 else 0x123456789ABC
        await Timer(PERIOD * (nmax - 1), unit="ns")
        await FallingEdge(dut.clk)
        out_mon = StreamMonitor(dut, "m_axis")        # for the record's stall below
        assert int(dut.m_axis_tvalid.value) == 0
        await FallingEdge(dut.clk)                     # the N-th sample was taken
        dut.s_axis_tvalid.value = 0
        dut.s_axis_tuser.value = 0
        for _ in range(SQ_LAT):                        # the last y^2 on its way
            assert int(dut.m_axis_tvalid.value) == 0 and int(dut.busy.value) == 1
            await FallingEdge(dut.clk)
        assert int(dut.m_axis_tvalid.value) == 1
        exp_s, exp_q = nmax * y, nmax * y * y          # im.window without a 1M-long list
        assert int(dut.m_axis_nsamp.value) == nmax
        assert dut.m_axis_sum.value.to_signed() == exp_s
        assert int(dut.m_axis_sumsq.value) == exp_q
        assert int(dut.m_axis_tag.value) == (
            (1 << w.tw) - 1 if y < 0 else 0x123456789ABC)
        assert dut.m_axis_min.value.to_signed() == dut.m_axis_max.value.to_signed() == y
        assert int(dut.m_axis_sat.value) == int(dut.m_axis_oor.value) == nmax
        assert int(dut.m_axis_tstamp.value) == k * nmax   # beats of the earlier windows
        assert int(dut.m_axis_count.value) == c and int(dut.m_axis_spread.value) == 0
        dut.m_axis_tready.value = 1
        await FallingEdge(dut.clk)
        dut.m_axis_tready.value = 0
        assert int(dut.busy.value) == 0
        assert out_mon.beats == 1
        out_mon.stop()


@cocotb.test()
async def large_values_default_widths(dut) -> None:
    """Windows of only extreme values, back to back (every clock valid, tready high)."""
    w = widths(dut)
    rng = random.Random(6)
    nmax = (1 << w.nw) - 1
    lengths = [min(nmax, rng.randrange(100, 400)) for _ in range(4)] + [1, 0, 1]
    for mode in ("min", "max"):
        clocks, ref = plan(rng, w, lengths, p_valid=1.0, p_ready=1.0, mode=mode)
        await run_plan(dut, w, clocks, ref)


# ------------------------------------------------------------------ back-to-back windows
@dataclass
class Run:
    """One start of a multi-window bench: n samples per window, nwin (the cfg_nwin input),
    and optionally a stop pulse ``stop_at`` clocks after the start clock."""

    n: int
    nwin: int
    stop_at: int | None = None


class Stream:
    """Per-clock levels of one handshake line: stretches of a random mode (always, dense,
    sparse, never for a long gap, alternating), each a few to a few tens of clocks."""

    MODES = {"always": 1.0, "dense": 0.8, "half": 0.5, "sparse": 0.15, "never": 0.0}

    def __init__(self, rng: random.Random, weights: dict[str, float], stretch: int = 30):
        self.rng, self.weights, self.stretch = rng, weights, stretch
        self.mode, self.left, self.phase = "always", 0, 0

    def next(self) -> int:
        rng = self.rng
        if self.left == 0:
            self.mode = rng.choices(list(self.weights), list(self.weights.values()))[0]
            self.left = rng.randrange(1, self.stretch + 1)
        self.left -= 1
        if self.mode == "alternate":
            self.phase ^= 1
            return self.phase
        return int(rng.random() < self.MODES[self.mode])


@dataclass
class Clock:
    """One clock of a multi-window bench: the inputs of its rising edge, and what the DUT
    showed: ``out`` read before the inputs were driven (after the previous edge), ``pulse``
    the combinational win_end / win_drop with the inputs applied."""

    inp: dict
    busy: int = 0
    valid: int = 0
    rec: im.InstrumentRecord | None = None
    gap: int = 0
    win_end: int = 0
    win_drop: int = 0


def read_rec(dut) -> tuple[im.InstrumentRecord, int]:
    return read(dut)["rec"], int(dut.m_axis_gap.value)


async def run_static(dut, w: Widths, rng: random.Random, runs: list[Run], *,
                     valid: Stream, ready: Stream, p_spurious: float = 0.05,
                     gap_max: int = 5, tail: int = 8) -> list[Clock]:
    """Drive the runs one after the other (each start when the DUT reads idle, after a
    random gap), with samples and tready from the streams; log every clock."""
    log: list[Clock] = []
    enc = Encoder(rng, w.cpr)
    lims = Limits(rng, w, p_change=0.1)
    ymask = (1 << w.dw) - 1
    todo = list(runs)
    nwin_span = 1 << (w_winw(dut) + 1)
    started: Run | None = None
    since = 0           # clocks since the current run's start clock
    wait = 0
    idle_tail = 0
    while True:
        await FallingEdge(dut.clk)
        c = Clock(inp={})
        c.busy, c.valid = int(dut.busy.value), int(dut.m_axis_tvalid.value)
        if c.valid:
            c.rec, c.gap = read_rec(dut)
        i = {"start": 0, "n": 0, "nwin": 0, "stop": 0, "tag": rng.randrange(1 << w.tw),
             "limit": lims.next(), "valid": valid.next(), "enc": enc.next(None),
             "ready": ready.next(), "y": 0, "user": 0}
        if started is not None:
            since += 1
            if started.stop_at is not None and since == started.stop_at:
                i["stop"] = 1
            # a start the DUT ignores: busy after the last edge (not just the start of the
            # clock before, which busy shows combinationally)
            if c.busy and not log[-1].inp["start"] and rng.random() < p_spurious:
                i["start"], i["n"] = 1, rng.randrange(1 << w.nw)
                i["nwin"] = rng.randrange(nwin_span)
        if not c.busy and (not log or not log[-1].inp["start"]):
            started = None
            if not todo:
                idle_tail += 1
                if idle_tail > tail:
                    break
            elif wait == 0:
                started = todo.pop(0)
                i["start"], i["n"], i["nwin"] = 1, started.n, started.nwin
                since, wait = 0, rng.randrange(gap_max + 1)
            else:
                wait -= 1
        if i["valid"]:
            i["y"] = sample(rng, w, "random", i["limit"])
            i["user"] = int(rng.random() < 0.25)
        dut.start.value = i["start"]
        dut.n_samples.value = i["n"]
        dut.cfg_nwin.value = i["nwin"]
        dut.stop.value = i["stop"]
        dut.tag_in.value = i["tag"]
        dut.cfg_limit.value = i["limit"]
        dut.s_axis_tvalid.value = i["valid"]
        dut.s_axis_tdata.value = i["y"] & ymask
        dut.s_axis_tuser.value = i["user"]
        dut.enc_count.value = i["enc"]
        dut.m_axis_tready.value = i["ready"]
        await ReadOnly()
        c.win_end, c.win_drop = int(dut.win_end.value), int(dut.win_drop.value)
        c.inp = i
        log.append(c)
        if len(log) > 200_000:
            raise AssertionError("the bench did not finish")
    return log


def w_winw(dut) -> int:
    return param(dut, "WINW")


@dataclass
class Expect:
    """What one start must give, from the models: its windows' records, the slot's fate of
    each, and the clocks busy stays high."""

    start: int
    records: list
    uses: list
    ends: list
    count: int          # windows the start asked for
    busy_to: int        # busy after the edges start .. busy_to - 1
    dropped: int
    beats: tuple[int, int, int] = (0, 0, 0)   # (count, sum y, sum y^2) of the raw beats from
                                              # the start to the last window's end
    got: list = field(default_factory=list)   # the DUT's records of this start, in order


def expect_runs(log: list[Clock], w: Widths, winw: int) -> list[Expect]:
    """Every accepted start of the log and what it must give, by the definitions: the beats
    after the start clock split into windows of N (nsfpga.model.integrator.split_windows),
    up to the stop edge; each window's record (window_records); the slot's drop rule
    (slot_schedule). A start is accepted when the previous one is over (busy_to)."""
    beats = [0]
    for c in log:
        beats.append(beats[-1] + c.inp["valid"])
    ready = [c.inp["ready"] for c in log]
    out: list[Expect] = []
    free_from = 0
    for s, c in enumerate(log):
        if not c.inp["start"] or s < free_from:
            continue
        n, count = c.inp["n"], im.window_count(c.inp["nwin"], winw)
        stop = next((j for j in range(s + 1, len(log)) if log[j].inp["stop"]), None)
        taken = []
        for j in range(s + 1, len(log) if stop is None else stop):
            if n == 0 or len(taken) == n * count:
                break
            if log[j].inp["valid"]:
                taken.append(j)
        wins = im.split_windows(len(taken), n, count)
        ends = [taken[r.stop - 1] for r in wins]
        if n == 0:
            acq_end = s
        elif len(wins) == count:
            acq_end = ends[-1]
        else:
            assert stop is not None, f"start at clock {s}: the log ended inside a window"
            acq_end = stop
        tags = [log[e].inp["tag"] for e in ends] if n else [c.inp["tag"]]
        recs = im.window_records(
            [log[j].inp["y"] for j in taken], [log[j].inp["user"] for j in taken],
            [log[j].inp["enc"] for j in taken], n=n, nwin=count, limit=c.inp["limit"],
            cpr=w.cpr, tstamp=beats[taken[0]] if taken else beats[s],
            count_at_start=c.inp["enc"], tags=tags, dw=w.dw, nw=w.nw, tsw=w.tsw)
        recs = recs[:len(ends)] if n else recs
        if n == 0:
            a = next((t for t in range(s + 1, len(log)) if ready[t]), None)
            uses = [im.SlotUse(s - im.FILL_CLOCKS, True, a, False)]
        else:
            uses = im.slot_schedule(ends, ready)
        accepts = [u.accept for u in uses if u.kept]
        assert None not in accepts, f"start at clock {s}: a record was never taken"
        busy_to = max([acq_end, *(a for a in accepts)])
        ys = [log[j].inp["y"] for j in range(s + 1, ends[-1] + 1) if log[j].inp["valid"]] \
            if ends else []
        out.append(Expect(s, recs, uses, ends, count, busy_to,
                          sum(not u.kept for u in uses),
                          (len(ys), sum(ys), sum(y * y for y in ys))))
        free_from = busy_to + 1
    return out


def check_static(log: list[Clock], w: Widths, winw: int) -> list[Expect]:
    """The DUT's log against expect_runs: every beat on m_axis (clock and record, gap flag
    included), tvalid and busy at every clock, the win_end and win_drop pulses."""
    exp = expect_runs(log, w, winw)
    want_beats, want_valid, want_busy = {}, set(), set()
    want_end, want_drop = set(), set()
    for x in exp:
        want_busy.update(range(x.start + 1, x.busy_to + 1))   # read after edges s .. to-1
        want_end.update(x.ends)
        for rec, u in zip(x.records, x.uses, strict=True):
            if u.kept:
                want_beats[u.accept] = (rec, int(u.gap))
                want_valid.update(range(u.end + im.FILL_CLOCKS + 1, u.accept + 1))
            else:
                want_drop.add(u.end)
    got_beats = {}
    for k, c in enumerate(log):
        start_prev = k > 0 and log[k - 1].inp["start"]
        assert c.busy == int(k in want_busy or bool(start_prev)), f"clock {k}: busy {c.busy}"
        assert c.valid == int(k in want_valid), f"clock {k}: tvalid {c.valid}"
        assert c.win_end == int(k in want_end), f"clock {k}: win_end {c.win_end}"
        assert c.win_drop == int(k in want_drop), f"clock {k}: win_drop {c.win_drop}"
        if c.valid and c.inp["ready"]:
            got_beats[k] = (c.rec, c.gap)
    assert sorted(got_beats) == sorted(want_beats)
    for k, (rec, gap) in got_beats.items():
        want, want_gap = want_beats[k]
        assert rec == want, f"beat at clock {k}: {diff_fields(rec, want)}"
        assert gap == want_gap, f"beat at clock {k}: gap {gap}"
    for x in exp:
        x.got = [got_beats[u.accept][0] for u in x.uses if u.kept]
    return exp


async def static_bench(dut, runs: list[Run], seed: int, valid: dict, ready: dict,
                       **kw) -> list[Expect]:
    w = widths(dut)
    await start(dut)
    rng = random.Random(seed)
    log = await run_static(dut, w, rng, runs, valid=Stream(rng, valid),
                           ready=Stream(rng, ready), **kw)
    return check_static(log, w, w_winw(dut))


def accounting(exp: list[Expect], w: Widths) -> None:
    """Every sample in exactly one window, from the DUT's records alone: the stamps of a
    start's records step by a whole number of windows of N (a dropped window leaves a hole
    of exactly N, never an overlap), and when none was dropped and none cut short the sums
    over its records equal those over every sample beat from the start to the last window's
    end (count, sum y, sum y^2)."""
    for x in exp:
        n = x.got[0].n if x.got else 0
        if not n:
            continue
        t0 = x.got[0].tstamp
        ks = [k for k, u in enumerate(x.uses) if u.kept]   # the window number of each
        assert ks[0] == 0 and len(ks) == len(x.got)
        for k, rec in zip(ks, x.got, strict=True):
            assert rec.n == n and rec.tstamp == (t0 + k * n) % (1 << w.tsw), (x.start, k, rec)
        if not x.dropped and len(x.ends) == x.count:
            got = (sum(r.n for r in x.got), sum(r.sum for r in x.got),
                   sum(r.sumsq for r in x.got))
            assert got == x.beats, (x.start, got, x.beats)


@cocotb.test()
async def back_to_back_windows(dut) -> None:
    """Many starts of many windows (N = 1, 2, odd, even, up to 12; nwin 0 .. 12 or the
    largest), samples on consecutive clocks, in bursts and after long gaps, tready with
    long stalls that force drops: every record, its gap flag, its beat clock, tvalid, busy
    and the win_end / win_drop pulses against the models."""
    w = widths(dut)
    rng = random.Random(31 + w.nw)
    nmax, wmax = (1 << w.nw) - 1, 1 << w_winw(dut)
    runs = [Run(1, 5), Run(2, 4), Run(3, 3), Run(4, 1), Run(0, 3), Run(5, 0)]
    runs += [Run(min(nmax, rng.choice((1, 2, 3, 4, 5, 6, 7, 8, 11, 12))),
                 min(wmax, rng.randrange(2, 13))) for _ in range(22)]
    exp = await static_bench(dut, runs, 7, valid={"always": 2, "dense": 2, "half": 1,
                                                  "sparse": 1, "never": 1, "alternate": 1},
                             ready={"always": 4, "dense": 2, "half": 1, "never": 2})
    accounting(exp, w)
    kept = [u for x in exp for u in x.uses if u.kept]
    assert sum(x.dropped for x in exp) >= 5 and any(u.gap for u in kept)
    assert sum(len(x.records) for x in exp) >= min(120, 3 * len(runs))


@cocotb.test()
async def every_clock_a_sample(dut) -> None:
    """A sample in every clock and tready always high: N >= 4 loses no window (a record
    leaves every 4 clocks at most), N = 1, 2 and 3 keep exactly what the slot rule allows."""
    w = widths(dut)
    nmax, wmax = (1 << w.nw) - 1, 1 << w_winw(dut)
    runs = [Run(min(nmax, n), min(wmax, 9)) for n in (1, 2, 3, 4, 7)]
    exp = await static_bench(dut, runs, 8, valid={"always": 1}, ready={"always": 1})
    accounting(exp, w)
    for x in exp:
        if x.records[0].n >= 4:
            assert x.dropped == 0
    assert exp[0].dropped > 0


@cocotb.test()
async def stop_in_every_phase(dut) -> None:
    """stop while a window fills, in the clock of a window's last sample, while a record
    completes and while one waits: the window in progress leaves no record and no win_end,
    earlier ones still go out, busy falls, and the next start runs normally."""
    w = widths(dut)
    nmax, wmax = (1 << w.nw) - 1, 1 << w_winw(dut)
    rng = random.Random(41)
    runs = []
    for _ in range(24):
        n = min(nmax, rng.randrange(1, 7))
        runs.append(Run(n, min(wmax, rng.randrange(2, 9)), stop_at=rng.randrange(1, 30)))
        if rng.random() < 0.3:
            runs.append(Run(min(nmax, 3), min(wmax, 2)))
    exp = await static_bench(dut, runs, 9, valid={"always": 3, "half": 1, "dense": 1},
                             ready={"always": 2, "never": 1, "half": 1}, p_spurious=0.0)
    accounting(exp, w)
    assert len(exp) == len(runs)
    assert sum(len(x.ends) < x.count for x in exp) >= 10


@cocotb.test()
async def largest_window_count(dut) -> None:
    """cfg_nwin = 2^WINW gives exactly 2^WINW windows and larger values wrap as documented
    (simulated in full for a narrow WINW). With the default WINW = 20 (2^20 windows, too
    long to simulate with a check per clock) the latched count is read from the block and,
    after a few windows, forced down to end the start: the counter has all WINW bits and
    counts every window end down to the last."""
    w = widths(dut)
    winw = w_winw(dut)
    nmax = (1 << w.nw) - 1
    if winw <= 6:
        runs = [Run(1, 1 << winw), Run(min(nmax, 3), 1 << winw), Run(min(nmax, 2), 0),
                Run(min(nmax, 3), (1 << winw) + 3), Run(1, (1 << (winw + 1)) - 1)]
        exp = await static_bench(dut, runs, 10, valid={"always": 3, "dense": 1},
                                 ready={"always": 1}, p_spurious=0.0)
        assert [len(x.ends) for x in exp] == [1 << winw, 1 << winw, 1, 3, (1 << winw) - 1]
        accounting(exp, w)
        return
    await start(dut)
    await FallingEdge(dut.clk)
    n = 3
    dut.start.value, dut.n_samples.value, dut.cfg_nwin.value = 1, n, 1 << winw
    dut.m_axis_tready.value = 1
    await FallingEdge(dut.clk)
    dut.start.value = 0
    assert int(dut.win_left.value) == (1 << winw) - 1
    dut.s_axis_tvalid.value = 1                   # a sample every clock from here on
    ends = 0
    for _ in range(5 * n):
        await ReadOnly()
        ends += int(dut.win_end.value)
        await FallingEdge(dut.clk)
    assert ends == 5 and int(dut.win_left.value) == (1 << winw) - 1 - 5
    dut.win_left.value = 1                        # two windows left: this one and one more
    clocks = 0
    while int(dut.busy.value):
        await ReadOnly()
        ends += int(dut.win_end.value)
        await FallingEdge(dut.clk)
        clocks += 1
        assert clocks < 20 * n
    assert ends == 7 and int(dut.win_left.value) == 0
    dut.s_axis_tvalid.value = 0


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


@pytest.mark.parametrize("cpr", [2, 3, 4, 1000, 1001, 4096, 460800])
def test_model_count_diff(cpr: int) -> None:
    """count_diff is congruent to c - c0, lies in (-CPR/2, CPR/2] (float bound), takes each
    value of that range once per c0; count_width is clog2 (float log2)."""
    rng = random.Random(cpr)
    cw = im.count_width(cpr)
    assert cw == math.ceil(math.log2(cpr)) and cpr - 1 < 1 << cw
    for c0 in {0, 1, cpr - 1, cpr // 2, rng.randrange(cpr)}:
        cs = range(cpr) if cpr <= 4096 else [rng.randrange(cpr) for _ in range(2000)]
        ds = [im.count_diff(c, c0, cpr) for c in cs]
        assert all((d - (c - c0)) % cpr == 0 for c, d in zip(cs, ds, strict=True))
        assert all(-cpr / 2 < d <= cpr / 2 for d in ds)
        if cpr <= 4096:
            assert len(set(ds)) == cpr


def test_model_spread_against_unwrap() -> None:
    """For a slow motion that stays within half a turn of its first count, the spread is
    the range of the unwrapped encoder angle (numpy.unwrap, float64) in counts; at rest 0."""
    rng = random.Random(5)
    for cpr in (1001, 4096, 460800):
        for _ in range(30):
            n = rng.randrange(1, 300)
            c0 = rng.choice((0, cpr - 1, rng.randrange(cpr)))
            steps = [rng.randrange(-3, 4) * max(1, cpr // 2000) for _ in range(n - 1)]
            pos = np.concatenate(([c0], c0 + np.cumsum(steps, dtype=np.int64)))
            if pos.size and np.abs(pos - c0).max() >= cpr / 2:
                continue
            counts = [int(p) % cpr for p in pos]
            r = im.instrument_window([0] * n, [0] * n, counts, limit=0, cpr=cpr, tstamp=0,
                                     count_at_start=0, dw=8, nw=10)
            ang = np.unwrap(2 * np.pi * np.array(counts, dtype=np.float64) / cpr)
            span = (ang.max() - ang.min()) * cpr / (2 * np.pi)
            assert abs(r.spread - span) < 1e-6 * cpr
            assert r.count == counts[n // 2]
        r = im.instrument_window([1, 2], [0, 0], [7, 7], limit=0, cpr=cpr, tstamp=3,
                                 count_at_start=5, dw=8, nw=10)
        assert r.spread == 0 and r.count == 7


def test_model_empty_window() -> None:
    """N = 0: min/max the empty-window values, the start's count and time stamp."""
    for dw, tsw in ((8, 10), (24, 48)):
        r = im.instrument_window([], [], [], limit=0, cpr=1001, tstamp=(1 << tsw) + 9,
                                 count_at_start=1000, dw=dw, nw=6, tsw=tsw)
        assert (r.n, r.sum, r.sumsq, r.sat, r.oor, r.spread) == (0, 0, 0, 0, 0, 0)
        assert r.min == (1 << (dw - 1)) - 1 and r.max == -(1 << (dw - 1))
        assert r.count == 1000 and r.tstamp == 9
    with pytest.raises(ValueError):
        im.instrument_window([1], [0], [1001], limit=0, cpr=1001, tstamp=0, count_at_start=0)
    with pytest.raises(ValueError):
        im.instrument_window([1], [0], [0], limit=1 << 8, cpr=1001, tstamp=0,
                             count_at_start=0, dw=8, nw=6)


PARAMS = [
    {},
    {"DW": 8, "NW": 6, "TW": 8, "CPR": 1001, "TSW": 7, "WINW": 5},
    {"DW": 16, "NW": 10, "TW": 16, "CPR": 4096, "TSW": 9, "WINW": 3},
    {"DW": 4, "NW": 3, "TW": 4, "CPR": 3, "TSW": 4, "WINW": 2},
]


@pytest.mark.parametrize("params", PARAMS, ids=["default", "dw8nw6cpr1001", "dw16nw10cpr4096",
                                                "dw4nw3cpr3"])
def test_window_integrator(sim: str, params: dict) -> None:
    run_block(sim, "window_integrator", rtl_sources("window_integrator"),
              test_module="test_window_integrator", parameters=params)
