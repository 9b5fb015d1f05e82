# SPDX-License-Identifier: Apache-2.0
"""sequencer against the rules of its specification and nsfpga.model.sequencer.targets.

The bench runs clock by clock (inputs driven and outputs read at falling edges) with:

* a turntable plant that reacts to each rising edge of ``step`` (dir = 1) by moving the
  count forward by a random 1..K counts after a short latency, ``speed`` counts per clock
  or one count every ``slow`` clocks, optionally with a bounce (+1 then back, or -1 then
  back), and drives enc_count / enc_moved directly (no quadrature here);
* random enc_illegal pulses and encoder disturbances while the integrator is busy;
* a fake integrator that raises integ_busy 0 or 1 clock after integ_start, samples the
  tag (pos_index, pos_count, pos_flags) at the end of its window, and sometimes holds
  busy for a long time (backpressure).

Everything is recorded per rising edge e: ``inp[e]`` the inputs the DUT sampled at e,
``out[e]`` its outputs after e. The checker then walks each seek by the rules: the
arrival test before every step pulse (no step when already there), step high and low
cfg_step_half clocks, in position after cfg_stable quiet clocks, integ_start exactly
cfg_settle clocks later, pos_count the count at that clock, the flags, the targets of
the model, acc_clear / acc_finish / done, the timeout and abort paths.
"""

from __future__ import annotations

import functools
import operator
import random
from dataclasses import dataclass, field

import cocotb
import pytest
from cocotb.triggers import FallingEdge, ReadOnly
from tb import params as dut_params
from tb import sim_is_verilator, start_clock

from hdl_runner import rtl_sources, run_block
from nsfpga.model import sequencer as sm

PERIOD = 10
OUTS = ("step", "dir", "integ_start", "integ_nsamp", "pos_index", "pos_count", "pos_flags",
        "busy", "done", "timeout_err", "aborted", "acc_clear", "acc_finish", "target",
        "in_position", "integ_nwin", "recording")


def params(dut) -> dict:
    return dut_params(dut, "CPR", "NW", "PW", "WINW")


@dataclass
class Cfg:
    npos: int
    step_int: int
    step_frac: int
    settle: int = 5
    window: int = 10
    step_half: int = 4
    stable: int = 6
    timeout: int = 0


@dataclass
class Plant:
    kmin: int = 1                # counts per step pulse: random in kmin..kmax
    kmax: int = 7
    latency: int = 1             # clocks from seeing step high to the first count
    speed: int = 1               # counts per clock while moving
    slow: int = 1                # clocks per move (>= 1)
    p_bounce: float = 0.0        # chance of a +-1 bounce after a step's motion
    p_illegal: float = 0.0       # chance of an enc_illegal pulse per clock
    p_disturb: float = 0.0       # chance per clock (integrator busy) of a +-1 jitter
    p_ill_handover: float = 0.0  # chance of enc_illegal in the clock busy falls
    stuck_from: int | None = None   # from this position index on, ignore steps
    jitter_from: int | None = None  # from this position index on, never stand still
    busy_min: int = 3            # fake integrator: window length in clocks
    busy_max: int = 12
    p_long: float = 0.2          # chance of a long hold of busy (backpressure)
    long_max: int = 300


@dataclass
class Rec:
    edge: int
    index: int
    count: int
    flags: int


@dataclass
class Trace:
    inp: list = field(default_factory=list)     # dicts, per rising edge
    out: list = field(default_factory=list)
    tags: list = field(default_factory=list)    # Rec sampled by the fake integrator


class Bench:
    def __init__(self, dut, rng: random.Random, cpr: int) -> None:
        self.dut, self.rng, self.cpr = dut, rng, cpr
        self.trace = Trace()
        self.count = 0
        self.moves: dict[int, int] = {}       # edge -> count change
        self.motion_end = 0                   # edge after the last scheduled move
        self.busy_left = 0
        self.busy_delay = -1
        self.tag_at = -1
        self.prev_step = 0
        self.plant = Plant()
        self.cfg: Cfg | None = None
        self.pending: dict[int, dict] = {}    # edge -> extra inputs (start, abort)
        self.edge = 0
        self.hook = None                      # hook(bench, f, outputs) before each drive

    def set_cfg(self, cfg: Cfg) -> None:
        self.cfg = cfg
        d = self.dut
        d.cfg_npos.value = cfg.npos
        d.cfg_step_int.value = cfg.step_int
        d.cfg_step_frac.value = cfg.step_frac
        d.cfg_settle.value = cfg.settle
        d.cfg_window.value = cfg.window
        d.cfg_step_half.value = cfg.step_half
        d.cfg_stable.value = cfg.stable
        d.cfg_timeout.value = cfg.timeout

    async def reset(self, count0: int) -> None:
        start_clock(self.dut, PERIOD)
        self.count = count0
        for name in ("start", "abort", "enc_moved", "enc_illegal", "pos_events", "integ_busy",
                     "record", "integ_win_end", "cfg_static_windows"):
            getattr(self.dut, name).value = 0
        self.dut.enc_count.value = count0
        self.dut.rst.value = 1
        for _ in range(3):
            await self.clock(rst=1)

    def schedule(self, first: int, deltas: list[int]) -> None:
        e = max(first, self.motion_end)
        for dlt in deltas:
            self.moves[e] = self.moves.get(e, 0) + dlt
            e += 1
        self.motion_end = e

    def plant_step(self, f: int, o: dict) -> None:
        """React to the outputs read at falling edge f (after rising edge f)."""
        p, rng = self.plant, self.rng
        rising = o["step"] == 1 and self.prev_step == 0
        self.prev_step = o["step"]
        idx = o["pos_index"]
        if rising and not (p.stuck_from is not None and idx >= p.stuck_from):
            k = rng.randint(p.kmin, p.kmax)
            deltas = []
            while k > 0:
                m = min(k, p.speed)
                deltas += [m] + [0] * (p.slow - 1)
                k -= m
            if rng.random() < p.p_bounce:
                deltas += rng.choice(([1, -1], [-1, 1], [1, 0, -1]))
            self.schedule(f + 1 + p.latency, deltas)
        if p.jitter_from is not None and idx >= p.jitter_from and o["busy"]:
            if f + 1 >= self.motion_end:
                self.schedule(f + 1, [rng.choice((1, -1)), 0][: rng.randint(1, 2)])
        if self.busy_left and rng.random() < p.p_disturb and f + 1 >= self.motion_end:
            self.schedule(f + 1, [1, -1])

    def integrator_step(self, f: int, o: dict) -> int:
        """Fake integrator; returns integ_busy for rising edge f+1."""
        p, rng = self.plant, self.rng
        if f == self.tag_at:
            self.trace.tags.append(Rec(f, o["pos_index"], o["pos_count"], o["pos_flags"]))
        if o["integ_start"]:
            window = rng.randint(p.busy_min, p.busy_max)
            hold = rng.randint(0, p.long_max) if rng.random() < p.p_long else rng.randint(0, 3)
            self.busy_delay = rng.randint(0, 1)
            self.busy_left = window + hold
            self.tag_at = f + window
            if self.busy_delay:
                return 0
        elif self.busy_delay == 1:
            self.busy_delay = 0
        if self.busy_left:
            self.busy_left -= 1
            return 1
        return 0

    async def clock(self, rst: int = 0, **extra) -> dict:
        """One falling edge: read the outputs, drive the inputs of the next rising edge."""
        await FallingEdge(self.dut.clk)
        f = self.edge
        o = {}
        for k in OUTS:
            v = getattr(self.dut, k).value
            o[k] = int(v) if v.is_resolvable else -1
        self.trace.out.append(o)
        if not rst:
            self.plant_step(f, o)
            busy = self.integrator_step(f, o)
            if self.hook:
                self.hook(self, f, o)
        else:
            busy = 0
        e = f + 1
        dlt = self.moves.pop(e, 0)
        self.count = (self.count + dlt) % self.cpr
        ill = not rst and self.rng.random() < self.plant.p_illegal
        if busy == 0 and self.trace.inp and self.trace.inp[-1]["integ_busy"]:
            ill = ill or self.rng.random() < self.plant.p_ill_handover
        ev = 0
        for b in range(2):
            if not rst and self.rng.random() < self.plant.p_illegal:
                ev |= 1 << b
        i = {"rst": rst, "start": 0, "abort": 0, "enc_count": self.count,
             "enc_moved": int(dlt % self.cpr != 0), "enc_illegal": int(ill),
             "pos_events": ev, "integ_busy": busy}
        i["pending"] = sum(self.moves.values())      # net motion still to come after e
        i.update(self.pending.pop(e, {}))
        i.update(extra)
        if len(self.trace.inp) == 0:
            self.trace.inp.append(dict(i, rst=1))    # edge 0: before the first read
        self.trace.inp.append(i)
        d = self.dut
        d.rst.value = i["rst"]
        d.start.value = i["start"]
        d.abort.value = i["abort"]
        d.enc_count.value = i["enc_count"]
        d.enc_moved.value = i["enc_moved"]
        d.enc_illegal.value = i["enc_illegal"]
        d.pos_events.value = i["pos_events"]
        d.integ_busy.value = i["integ_busy"]
        self.edge = e
        return o

    async def run_until_idle(self, max_clocks: int, start_edge: int) -> None:
        for _ in range(max_clocks):
            o = await self.clock()
            if self.edge > start_edge + 1 and o["busy"] == 0 and self.busy_left == 0:
                break
        else:
            raise AssertionError("seek did not end")
        for _ in range(4):
            await self.clock()

    async def seek(self, cfg: Cfg, max_clocks: int = 50000, extra: dict | None = None
                   ) -> int:
        """Start a seek at the next edge (plus `extra` inputs at given edge offsets) and run
        it to its end. Returns the start edge."""
        self.set_cfg(cfg)
        s = self.edge + 1
        self.pending[s] = {"start": 1}
        for off, ins in (extra or {}).items():
            self.pending.setdefault(s + off, {}).update(ins)
        await self.run_until_idle(max_clocks, s)
        return s


class SeekResult:
    def __init__(self) -> None:
        self.end = -1
        self.kind = ""          # "done", "timeout", "abort"
        self.positions: list[dict] = []


def arrived(target: int, count: int, cpr: int) -> bool:
    return sm.arrived(target, count, cpr)


def check_seek(tr: Trace, s: int, cfg: Cfg, cpr: int, tol: tuple[int, int] | None,
               rest_check: bool = True) -> SeekResult:
    """Walk one seek that started at edge s by the rules; return what happened."""
    inp, out = tr.inp, tr.out
    h = max(cfg.step_half, 1)
    res = SeekResult()
    assert inp[s]["start"] == 1 and out[s - 1]["busy"] == 0
    if cfg.npos == 0:
        return _empty(res, out, s)
    assert out[s]["acc_clear"] == 1 and out[s]["busy"] == 1
    assert out[s]["done"] == 0 and out[s]["timeout_err"] == 0 and out[s]["aborted"] == 0
    c0 = inp[s]["enc_count"]
    npos = cfg.npos
    tg = sm.targets(c0, npos, cfg.step_int, cfg.step_frac, cpr)
    aborts = [e for e in range(s + 1, len(inp)) if inp[e]["abort"]]
    abort_edge = aborts[0] if aborts else None
    step_rises: list[int] = []
    starts: list[int] = []

    def quiet_ok(p: int) -> bool:
        """enc_moved low at the cfg_stable edges up to p (the count restarts at reset)."""
        return all(not inp[x]["enc_moved"] and not inp[x]["rst"]
                   for x in range(p - cfg.stable + 1, p + 1))

    def finish(kind: str, e: int) -> SeekResult:
        res.kind, res.end = kind, e
        o = out[e]
        assert o["busy"] == 0 and o["done"] == 1 and o["step"] == 0, (kind, e, o)
        assert o["timeout_err"] == int(kind == "timeout"), (kind, e, o)
        assert o["aborted"] == int(kind == "abort"), (kind, e, o)
        assert o["acc_finish"] == int(kind == "done"), (kind, e, o)
        # nothing happened between s and e that the walk did not predict
        got_rises = [x for x in range(s, e + 1) if out[x]["step"] and not out[x - 1]["step"]]
        assert got_rises == step_rises, (got_rises, step_rises)
        got_starts = [x for x in range(s, e + 1) if out[x]["integ_start"]]
        assert got_starts == starts, (got_starts, starts)
        for x in range(s, e):
            assert out[x]["busy"] == 1 and out[x]["done"] == 0, x
            assert out[x]["acc_finish"] == 0 and (x == s or out[x]["acc_clear"] == 0), x
        for x in range(s, min(e + 4, len(out))):
            assert out[x]["dir"] == 1 and out[x]["integ_nsamp"] == cfg.window
            assert out[x]["integ_nwin"] == 1 and out[x]["recording"] == 0
        for x in range(e, min(e + 4, len(out))):
            assert out[x]["busy"] == 0 and out[x]["done"] == 1 and out[x]["step"] == 0
        return res

    def cut(e: int) -> str | None:
        """How the seek ends at edge e, if it does (abort wins over everything)."""
        if abort_edge is not None and e >= abort_edge:
            return "abort"
        return None


    S = s
    for i in range(npos):
        M = S + 1
        tmo = M + cfg.timeout - 1 if cfg.timeout else None
        pos = {"index": i, "target": tg[i], "S": S}
        res.positions.append(pos)

        def ends(e: int, tmo=tmo) -> str | None:
            if cut(e):
                return "abort"
            if tmo is not None and e >= tmo:
                return "timeout"
            return None

        def end_edge(kind: str, tmo=tmo) -> int:
            return abort_edge if kind == "abort" else tmo

        # MOVE: arrival check before every step pulse
        D = M
        while True:
            k = ends(D)
            if k:
                return finish(k, end_edge(k))
            if arrived(tg[i], inp[D]["enc_count"], cpr):
                A = D
                break
            step_rises.append(D)
            for x in range(D, D + 2 * h):
                if ends(x):
                    break
                assert out[x]["step"] == int(x < D + h), (x, D, h)
            D += 2 * h
        pos["arrived"] = A
        pos["steps"] = sum(1 for r in step_rises if r >= M)
        # STABLE: in position at the first edge P > A with cfg_stable quiet edges up to P
        P = A + 1
        while True:
            if cut(P):
                return finish("abort", abort_edge)
            if quiet_ok(P):                  # in position wins over the timeout
                break
            if ends(P):
                return finish("timeout", tmo)
            P += 1
        for x in range(M, P):
            assert out[x]["in_position"] == 0, x
        pos["in_position"] = P
        # SETTLE
        E0 = P + 1 + cfg.settle
        for x in range(P, E0 + 1):
            if cut(x):
                return finish("abort", abort_edge)
            assert out[x]["in_position"] == 1, x
        assert out[E0]["integ_start"] == 1, (E0, out[E0])
        starts.append(E0)
        assert out[E0]["pos_count"] == inp[E0]["enc_count"]
        pos["count"] = out[E0]["pos_count"]
        if rest_check:
            # the plant had come to rest: the count at arrival plus what was still on
            # its way then (bounces are net zero; nothing else moves it before E0)
            assert pos["count"] == (inp[A]["enc_count"] + inp[A]["pending"]) % cpr, i
        if tol is not None:
            d = (pos["count"] - tg[i]) % cpr
            d = d - cpr if d > cpr // 2 else d
            assert tol[0] <= d <= tol[1], (i, pos["count"], tg[i], d)
        # ACQ: busy ignored at E0+1; the first later edge with integ_busy low ends it
        E = E0 + 2
        while inp[E]["integ_busy"]:
            E += 1
        # flags, index, count and target over the position
        ill = 0
        mov = 0
        for x in range(S, E):
            if cut(x):
                break
            ill |= inp[x]["enc_illegal"] | inp[x].get("pos_events", 0) << 1
            if x > E0:
                mov |= inp[x]["enc_moved"]
            o = out[x]
            assert o["pos_flags"] == (ill << 1) | mov, (x, o["pos_flags"], ill, mov)
            assert o["pos_index"] == i and o["target"] == tg[i], (x, o)
            if x >= E0:
                assert o["pos_count"] == pos["count"], x
        if cut(E):
            return finish("abort", abort_edge)
        pos["E"] = E
        if i == npos - 1:
            return finish("done", E)
        assert out[E]["pos_index"] == i + 1
        S = E
    raise AssertionError("unreachable")


def _empty(res: SeekResult, out: list, s: int) -> SeekResult:
    res.kind, res.end = "empty", s
    o = out[s]
    assert o["done"] == 1 and o["busy"] == 0 and o["acc_finish"] == 0 and o["acc_clear"] == 1
    assert all(out[x]["busy"] == 0 and out[x]["step"] == 0 for x in range(s, s + 4))
    return res


def check_tags(tr: Trace, res: SeekResult) -> None:
    """The fake integrator's tag samples: the current position's index, count, flags."""
    for pos in res.positions:
        if "E" not in pos:
            continue
        tags = [t for t in tr.tags if pos["in_position"] < t.edge < pos["E"]]
        assert len(tags) == 1, (pos, tags)
        t = tags[0]
        assert t.index == pos["index"] and t.count == pos["count"], (t, pos)
        assert t.flags == tr.out[t.edge]["pos_flags"]


def setup(p: dict, n: int) -> Cfg:
    si, sf = sm.step_registers(p["CPR"], n)
    return Cfg(npos=n, step_int=si, step_frac=sf)


def plant_for(cpr: int, n: int) -> Plant:
    """A plant that finishes each step within the default step period (2 x 4 clocks)."""
    per_pos = cpr // n
    if per_pos > 2000:                    # default CPR: big strides, many counts a clock
        k = max(1, per_pos // 40)
        return Plant(kmin=k // 2, kmax=k, speed=max(1, k // 5))
    return Plant()


async def start_bench(dut, seed: int, count0: int | None = None) -> tuple[Bench, dict]:
    p = params(dut)
    rng = random.Random(seed)
    b = Bench(dut, rng, p["CPR"])
    await b.reset(rng.randrange(p["CPR"]) if count0 is None else count0)
    return b, p


def n_for(cpr: int) -> int:
    return {3600: 7, 1001: 10}.get(cpr, 5)


@cocotb.test()
async def seeks_with_backpressure_and_noise(dut) -> None:
    """Full seeks (odd n / CPR not a multiple of n), bounce, illegal pulses, encoder
    disturbances while acquiring, long busy holds, a start while busy (ignored)."""
    b, p = await start_bench(dut, 1)
    cpr = p["CPR"]
    n = n_for(cpr)
    for rep, c0 in enumerate((None, cpr - 1, 0)):
        if c0 is not None:
            b.count = c0
        b.plant = plant_for(cpr, n)
        b.plant.p_bounce = 0.3
        b.plant.p_illegal = 0.004
        b.plant.p_disturb = 0.05
        b.plant.p_ill_handover = 0.5
        cfg = setup(p, n)
        cfg.settle, cfg.stable, cfg.window = 3 + rep, 4 + 2 * rep, 10
        s = await b.seek(cfg, extra={57: {"start": 1}})
        tol = (-1, b.plant.kmax + 1)
        res = check_seek(b.trace, s, cfg, cpr, tol)
        assert res.kind == "done" and len(res.positions) == n
        check_tags(b.trace, res)
    # coverage: both flags were raised somewhere (check_seek verified them exactly)
    flags = [t.flags for t in b.trace.tags]
    assert any(f & 1 for f in flags) and any(f & 2 for f in flags), flags


@cocotb.test()
async def exact_arrival_no_overshoot(dut) -> None:
    """One count per step: the sequencer stops exactly on every target; position 0 takes
    no step at all; step_half = 0 works as 1; stable = settle = 0."""
    b, p = await start_bench(dut, 2)
    cpr = p["CPR"]
    n = n_for(cpr) if cpr < 5000 else 3
    cfg = setup(p, n)
    if cpr >= 5000:                       # keep it short: few counts per position
        cfg.step_int, cfg.step_frac = 37, 0x9000_0000
    b.plant = Plant(kmin=1, kmax=1, latency=0)
    cfg.step_half, cfg.stable, cfg.settle, cfg.window = 0, 0, 0, 3
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, (0, 0))
    assert res.kind == "done"
    assert res.positions[0]["steps"] == 0
    assert [q["count"] for q in res.positions] == sm.targets(
        b.trace.inp[s]["enc_count"], n, cfg.step_int, cfg.step_frac, cpr)
    check_tags(b.trace, res)
    # and with a longer step period and stability time (and a short step, to be quick)
    cfg.step_half, cfg.stable, cfg.settle = 3, 9, 7
    cfg.step_int, cfg.step_frac = 23, 0x6789_ABCD
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, (0, 0))
    assert res.kind == "done"
    check_tags(b.trace, res)


@cocotb.test()
async def slow_plant_overshoots(dut) -> None:
    """A plant slower than the step period: steps pile up and it overshoots, but every
    decision still follows the arrival rule and stability is waited for."""
    b, p = await start_bench(dut, 3)
    cpr = p["CPR"]
    n = n_for(cpr)
    cfg = setup(p, n)
    if cpr >= 5000:
        cfg.step_int, cfg.step_frac = 150, 0x1234_5678
    b.plant = Plant(kmin=1, kmax=3, latency=2, slow=2, p_bounce=0.2)
    cfg.step_half, cfg.stable, cfg.settle = 2, 12, 4
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, None)
    over = [(q["count"] - q["target"]) % cpr for q in res.positions]
    assert max(over) > b.plant.kmax, over          # it did overshoot, as planned
    assert res.kind == "done"
    check_tags(b.trace, res)


@cocotb.test()
async def timeout_then_restart(dut) -> None:
    """The plant sticks at position 2: timeout_err and done at exactly cfg_timeout clocks
    of that move; an encoder that never stands still times out too; a new start clears
    the error and runs a full seek."""
    b, p = await start_bench(dut, 4)
    cpr = p["CPR"]
    n = n_for(cpr)
    cfg = setup(p, n)
    b.plant = plant_for(cpr, n)
    b.plant.stuck_from = 2
    per_pos_steps = (cpr // n) // max(1, (b.plant.kmin + b.plant.kmax) // 2) + 4
    cfg.timeout = 8 * 2 * per_pos_steps + 200
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, None)
    assert res.kind == "timeout" and len(res.positions) == 3
    assert res.end == res.positions[2]["S"] + cfg.timeout
    # never stable: jitter while moving and waiting
    b.plant = plant_for(cpr, n)
    b.plant.jitter_from = 1
    cfg.stable = 6
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, None)
    assert res.kind == "timeout" and len(res.positions) == 2
    # the tightest timeout a seek still meets, and one clock less: a deterministic plant
    # from the same c0 repeats its motion exactly
    c0 = b.rng.randrange(cpr)
    plant = plant_for(cpr, n)
    plant.kmin = plant.kmax
    cfg.timeout, cfg.stable = 0, 3
    needed = []
    for timeout in (0, None, -1):
        b.plant = Plant(**vars(plant))
        b.count = c0
        if timeout is None:
            cfg.timeout = max(needed)
        elif timeout == -1:
            cfg.timeout = max(needed) - 1
        s = await b.seek(cfg)
        res = check_seek(b.trace, s, cfg, cpr, (0, plant.kmax))
        if timeout == 0:
            needed = [q["in_position"] - q["S"] for q in res.positions]
        if timeout == -1:
            worst = needed.index(max(needed))
            assert res.kind == "timeout" and len(res.positions) == worst + 1, res.kind
        else:
            assert res.kind == "done", res.kind
            assert [q["in_position"] - q["S"] for q in res.positions] == needed


@cocotb.test()
async def abort_paths(dut) -> None:
    """abort while moving, while settling, while the integrator is busy; npos = 0; and a
    normal seek after them."""
    b, p = await start_bench(dut, 5)
    cpr = p["CPR"]
    n = n_for(cpr)
    for when in (40, 200, 450):
        b.plant = plant_for(cpr, n)
        b.plant.p_long = 0.0
        cfg = setup(p, n)
        s = await b.seek(cfg, extra={when: {"abort": 1}})
        res = check_seek(b.trace, s, cfg, cpr, None)
        assert res.kind == "abort" and res.end == s + when, (res.kind, res.end, s + when)
    # abort while idle does nothing
    for _ in range(3):
        await b.clock(abort=1)
    assert b.trace.out[-1]["aborted"] == 1 and b.trace.out[-1]["busy"] == 0
    # npos = 0: ends at once, no acc_finish
    cfg = setup(p, 1)
    cfg.npos = 0
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, cpr, None)
    assert res.kind == "empty"
    assert b.trace.out[s]["aborted"] == 0
    # n = 1 and a normal seek
    for npos in (1, n):
        b.plant = plant_for(cpr, n)
        cfg = setup(p, npos)
        s = await b.seek(cfg)
        res = check_seek(b.trace, s, cfg, cpr, (0, b.plant.kmax))
        assert res.kind == "done" and len(res.positions) == npos


@cocotb.test()
async def half_turn_boundary(dut) -> None:
    """Arrival at d = (target - count) mod CPR exactly ceil(CPR/2) (passed by half a turn:
    arrived, no step) and at d one less (not arrived: it steps). The encoder jumps in the
    first clock of the integrator's busy time (MOVED is set from that clock on)."""
    b, p = await start_bench(dut, 7)
    cpr = p["CPR"]
    n = n_for(cpr)
    half = (cpr + 1) // 2
    cfg = setup(p, n)
    b.plant = plant_for(cpr, n)
    b.plant.p_long = 0.0
    b.set_cfg(cfg)
    s = b.edge + 1
    jumps = {0: half, 1: half - 1}            # position -> d at the next position's start

    def jump(bench: Bench, f: int, o: dict) -> None:
        if o["integ_start"] and o["pos_index"] in jumps:    # f = E0: jump at edge E0 + 1
            tg = sm.targets(bench.trace.inp[s]["enc_count"], n, cfg.step_int,
                            cfg.step_frac, cpr)
            want = (tg[o["pos_index"] + 1] - jumps.pop(o["pos_index"])) % cpr
            bench.moves[f + 1] = (want - bench.count) % cpr

    b.hook = jump
    b.pending[s] = {"start": 1}
    await b.run_until_idle(50000, s)
    b.hook = None
    res = check_seek(b.trace, s, cfg, cpr, None, rest_check=False)
    assert res.kind == "done"
    assert res.positions[1]["steps"] == 0 and res.positions[2]["steps"] > 0
    q = res.positions
    assert (q[1]["target"] - q[1]["count"]) % cpr == half    # left where it was
    for pos in q[2:]:
        assert 0 <= (pos["count"] - pos["target"]) % cpr <= b.plant.kmax, pos
    assert all(t.flags & 1 for t in b.trace.tags[:2])


# ------------------------------------------------------------------ static recording
@dataclass
class StaticRun:
    """One static recording on the bench: its window count, when (edges after the record
    edge) to abort, if at all, and the fake integrator's pace."""

    windows: int
    abort_at: int | None = None
    gap_max: int = 4          # edges between window ends: 1 (consecutive) .. gap_max + 1
    hold_max: int = 12        # edges integ_busy stays high after the last window end


async def static_recording(b: Bench, run: StaticRun, p: dict) -> dict:
    """A static recording against a fake integrator: integ_busy from the edge that takes
    integ_start, integ_win_end pulses (also on consecutive edges) for each window, busy held
    a while after the last one, an end at once on integ_stop; encoder motion and events at
    random. The record command goes in at edge 1 of the log; per edge the inputs, the
    outputs after the edge before, and the tag (pos_index, pos_flags) at each window end."""
    d, rng = b.dut, b.rng
    b.set_cfg(setup(p, 3))
    d.cfg_window.value = win_n = rng.randrange(1, 1 << p["NW"])
    d.cfg_static_windows.value = run.windows
    log: dict = {"inp": [], "out": [], "tags": [], "ends": [], "stop": [], "r": 1,
                 "window": win_n}
    ends_left, next_end, hold, busy = run.windows, None, None, 0
    for edge in range(40 * max(run.windows, 1) + 200):
        await FallingEdge(d.clk)
        o = {k: int(getattr(d, k).value) for k in OUTS}
        log["out"].append(o)
        i = {"record": int(edge == 1), "abort": int(run.abort_at is not None and
                                                    edge == 1 + run.abort_at),
             "moved": int(rng.random() < 0.1), "ill": int(rng.random() < 0.03),
             "ev": rng.randrange(4) if rng.random() < 0.05 else 0, "win_end": 0}
        if o["integ_start"]:           # taken at this edge: busy from here
            busy, next_end = 1, edge + 1 + rng.randrange(run.gap_max + 1)
        if busy and edge == next_end and ends_left:
            i["win_end"] = 1
            log["tags"].append((o["pos_index"], o["pos_flags"]))
            log["ends"].append(edge)
            ends_left -= 1
            next_end = edge + 1 + rng.randrange(run.gap_max + 1)
            if not ends_left:
                hold = edge + rng.randrange(1, run.hold_max + 1)
        if hold is not None and edge >= hold:
            busy, hold = 0, None
        i["busy"] = busy
        b.count = (b.count + i["moved"]) % b.cpr
        d.rst.value = 0
        d.record.value = i["record"]
        d.abort.value = i["abort"]
        d.enc_count.value = b.count
        d.enc_moved.value = i["moved"]
        d.enc_illegal.value = i["ill"]
        d.pos_events.value = i["ev"]
        d.integ_busy.value = busy
        d.integ_win_end.value = i["win_end"]
        await ReadOnly()
        log["stop"].append(int(d.integ_stop.value))
        if log["stop"][-1]:            # the integrator's acquisition ends at this edge
            ends_left, next_end, hold = 0, None, edge + rng.randrange(4)
        log["inp"].append(i)
        if edge > 4 and not o["busy"] and not busy and not i["record"]:
            break
    else:
        raise AssertionError("the recording did not end")
    await FallingEdge(d.clk)
    d.record.value = d.abort.value = d.integ_win_end.value = 0
    return log


def static_end(log: dict, run: StaticRun) -> int:
    """The edge after which the recording is over: an abort edge from r + 1, or the first
    edge from r + 2 that sees integ_busy low; the record edge itself for 0 windows."""
    r, inp = log["r"], log["inp"]
    if run.windows == 0:
        return r
    return next(x for x in range(r + 1, len(inp))
                if inp[x]["abort"] or (x >= r + 2 and not inp[x]["busy"]))


def check_static(log: dict, run: StaticRun) -> None:
    """The recording by the rules: integ_start once, right after the record edge, with
    integ_nwin = the window count and integ_nsamp = WINDOW_N; recording and busy until the
    end (static_end); no step, acc_clear or acc_finish; each window's tag as
    sequencer.static_tags defines it; integ_stop exactly with an abort while recording;
    done (and aborted) afterwards."""
    inp, out, r = log["inp"], log["out"], log["r"]
    moved = [i["moved"] for i in inp]
    events = [i["ill"] | i["ev"] << 1 for i in inp]
    want = sm.static_tags(r, log["ends"], moved, events)
    assert log["tags"] == want, (log["tags"], want)
    end = static_end(log, run)
    on = run.windows > 0
    for x in range(r + 1, min(end + 4, len(out))):
        o = out[x]                                   # after edge x - 1
        rec = int(on and x <= end)
        assert o["recording"] == rec and o["busy"] == rec, (run, x, o)
        assert o["integ_start"] == int(on and x == r + 1), (x, o)
        assert o["step"] == 0 and o["acc_clear"] == 0 and o["acc_finish"] == 0, (x, o)
        assert o["integ_nwin"] == (run.windows if rec else 1), (x, o)
        assert o["integ_nsamp"] == log["window"], (x, o)
        if x > end:
            assert o["done"] == 1 and o["aborted"] == int(on and inp[end]["abort"]), (x, o)
    assert log["stop"] == [int(on and i["abort"] and r < x <= end)
                           for x, i in enumerate(inp)]
    if run.abort_at is None:
        assert len(log["ends"]) == run.windows


async def index_wraps(dut) -> None:
    """pos_index counts window ends mod 2^16 in a recording: forced to 2^16 - 2 (as if that
    many windows had ended), the next window ends on consecutive edges take it to
    2^16 - 1, 0, 1."""
    d = dut
    await FallingEdge(d.clk)
    d.cfg_static_windows.value = 1
    d.record.value = 1                                 # taken at edge r
    await FallingEdge(d.clk)
    d.record.value = 0
    d.integ_busy.value = 1                             # edge r + 1 takes integ_start
    await FallingEdge(d.clk)
    d.pos_index.value = (1 << 16) - 2
    await FallingEdge(d.clk)
    d.integ_win_end.value = 1                          # a window end at every edge
    seen = []
    for _ in range(4):
        assert int(d.recording.value) == 1
        seen.append(int(d.pos_index.value))
        await FallingEdge(d.clk)
    assert seen == [(1 << 16) - 2, (1 << 16) - 1, 0, 1], seen
    d.integ_win_end.value = 0
    d.integ_busy.value = 0
    await FallingEdge(d.clk)
    await FallingEdge(d.clk)
    assert int(d.recording.value) == 0 and int(d.done.value) == 1


@cocotb.test()
async def static_recordings(dut) -> None:
    """Static recordings: 1, 2, 3 and many windows (2^WINW in a narrow build), window ends
    on consecutive edges and further apart, flags per window, abort mid-recording and right
    after the start, 0 windows; the index field wrapping at 2^16 (index_wraps); a seek after
    them runs as before."""
    b, p = await start_bench(dut, 9)
    winw = p["WINW"]
    most = 1 << winw
    runs = [StaticRun(1), StaticRun(2, gap_max=0), StaticRun(3), StaticRun(0),
            StaticRun(min(40, most), gap_max=2), StaticRun(most if winw <= 6 else 25, gap_max=0),
            StaticRun(min(30, most), abort_at=17), StaticRun(5, abort_at=1),
            StaticRun(4, abort_at=2)]
    flags = 0
    for run in runs:
        log = await static_recording(b, run, p)
        check_static(log, run)
        flags |= functools.reduce(operator.or_, (f for _, f in log["tags"]), 0)
        if run.abort_at is not None and run.windows > run.abort_at:
            assert len(log["ends"]) < run.windows
    assert flags == 0b1111, bin(flags)       # every flag was raised in some window
    # the wrap's start is forced into pos_index, an output port: Verilator's top-level
    # outputs cannot be written from cocotb, so this part runs on Icarus
    if not sim_is_verilator():
        await index_wraps(dut)
    # a seek after the recordings (after quiet clocks the bench's trace sees)
    for _ in range(40):
        await b.clock()
    b.plant = plant_for(p["CPR"], 3)
    cfg = setup(p, 3)
    s = await b.seek(cfg)
    res = check_seek(b.trace, s, cfg, p["CPR"], (0, b.plant.kmax))
    assert res.kind == "done" and len(res.positions) == 3


def test_model_targets() -> None:
    """The model: exact formula = integer accumulator, the step registers sum to one turn
    (to within npos/2 LSB of 2^-32), odd n and non-divisors of CPR."""
    rng = random.Random(6)
    for cpr in (460800, 3600, 1001, 7):
        for n in (1, 2, 3, 7, 10, 90, 4096):
            si, sf = sm.step_registers(cpr, n)
            total = n * ((si << 32) + sf)
            assert abs(total - (cpr << 32)) <= n, (cpr, n)
            for c0 in (0, cpr - 1, rng.randrange(cpr)):
                t = sm.targets(c0, n, si, sf, cpr)
                assert t == sm.targets_accumulator(c0, n, si, sf, cpr)
                assert t[0] == c0
                # the definition (docs/architecture.md), in exact integers:
                # floor(c0 + i (STEP_INT + STEP_FRAC / 2^32) + 1/2) mod CPR
                step = (si << 32) + sf
                assert t == [(((c0 << 32) + i * step + (1 << 31)) >> 32) % cpr
                             for i in range(n)]
                # and within one count of the ideal c0 + i CPR / n (rounded half up,
                # exactly), for every CPR and n, CPR < n included
                ideal = [(2 * c0 * n + 2 * i * cpr + n) // (2 * n) for i in range(n)]
                for got, want in zip(t, ideal, strict=True):
                    assert (got - want) % cpr in (0, 1, cpr - 1), (cpr, n, c0, got, want)


PARAMS = [{"CPR": 3600, "PW": 6, "NW": 8, "WINW": 5}, {"CPR": 1001, "PW": 4, "NW": 8, "WINW": 3},
          {}]


@pytest.mark.parametrize("params", PARAMS, ids=["cpr3600", "cpr1001", "default"])
def test_sequencer(sim: str, params: dict) -> None:
    run_block(sim, "sequencer", rtl_sources("sequencer"), test_module="test_sequencer",
              parameters=params)
