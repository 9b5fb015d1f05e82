"""quad_decoder against nsfpga.model.quadrature (decoding from the definition).

The testbench drives the pins at falling edges and reads the outputs at falling edges, so
the pins driven at falling edge f show in the outputs read at falling edge f + LATENCY.
"""

from __future__ import annotations

import json
import os
import random

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from hdl_runner import rtl_sources, run_block
from nsfpga.model import quadrature as qm

RESET_CLOCKS = 6
OUTPUTS = ("count", "moved", "fwd", "bwd", "illegal", "illegal_count", "index")


def params() -> tuple[int, int]:
    p = json.loads(os.environ["NSFPGA_PARAMS"])
    return p.get("CPR", 460800), p.get("ICW", 16)


async def run(dut, moves: list[int], z: list[int], loads: dict[int, int]) -> list[dict]:
    """Drive a per-clock phase-step sequence (plus Z and loads at falling edges).

    Returns the outputs read at every falling edge. ``loads`` maps a falling edge to the
    value driven on load_value with load = 1 there.
    """
    Clock(dut.clk, 10, unit="ns").start(start_high=False)
    moves = [0] * RESET_CLOCKS + moves + [0] * (qm.LATENCY + 2)
    z = [0] * RESET_CLOCKS + z + [0] * (len(moves) - RESET_CLOCKS - len(z))
    a, b = qm.waveform(moves[1:], phase0=0)
    dut.rst.value = 1
    dut.load.value = 0
    dut.load_value.value = 0
    seen = []
    for f in range(len(moves)):
        await FallingEdge(dut.clk)
        seen.append({k: getattr(dut, k).value for k in OUTPUTS})
        dut.rst.value = 1 if f < RESET_CLOCKS - 1 else 0
        dut.a.value, dut.b.value, dut.z.value = a[f], b[f], z[f]
        if f in loads:
            dut.load.value, dut.load_value.value = 1, loads[f]
        else:
            dut.load.value = 0
    return [{k: to_int(v) for k, v in s.items()} for s in seen], a, b, z


def to_int(v) -> int:
    """The value as an int, -1 if it holds X or Z (before the reset took effect)."""
    return int(v) if v.is_resolvable else -1


def check(seen, a, b, z, loads, cpr, icw) -> None:
    # load driven at falling edge g acts at rising edge g+1: model clock g+1-LATENCY
    model = qm.decode(a, b, cpr, 0, z=z, icw=icw,
                      loads={g + 1 - qm.LATENCY: v for g, v in loads.items()})
    moved = model.moved
    for k in range(RESET_CLOCKS, len(seen) - qm.LATENCY):
        got = seen[k + qm.LATENCY]
        exp = {"count": model.count[k], "moved": moved[k], "fwd": model.fwd[k],
               "bwd": model.bwd[k], "illegal": model.illegal[k],
               "illegal_count": model.illegal_count[k], "index": model.index[k]}
        assert got == exp, f"clock {k}: got {got}, expected {exp}"


def motion(rng: random.Random, clocks: int, p_illegal: float = 0.002,
           max_period: int = 8) -> list[int]:
    """Random motion profile: segments of constant direction and speed, reversals,
    pauses and occasional illegal jumps. At most one phase step per clock."""
    out: list[int] = []
    while len(out) < clocks:
        kind = rng.random()
        if kind < 0.1:                               # pause
            out += [0] * rng.randrange(1, 40)
            continue
        direction = rng.choice((1, -1))
        period = 1 if kind < 0.35 else rng.randrange(1, max_period + 1)
        for _ in range(rng.randrange(1, 120)):
            if rng.random() < p_illegal:
                out.append(2)
            else:
                out.append(direction)
            out += [0] * (period - 1)
        if rng.random() < 0.3:                       # immediate reversal, 1 clock apart
            out += [-direction, direction, -direction]
    return out[:clocks]


def index_pulses(rng: random.Random, clocks: int) -> list[int]:
    z = [0] * clocks
    t = rng.randrange(5, 50)
    while t < clocks - 8:
        for i in range(rng.randrange(1, 6)):
            z[t + i] = 1
        t += rng.randrange(8, 400)
    return z


@cocotb.test()
async def latency_and_single_steps(dut) -> None:
    """One forward and one backward edge: the count moves exactly LATENCY clocks after."""
    cpr, icw = params()
    moves = [0] * 10 + [1] + [0] * 10 + [-1] + [0] * 10 + [-1] + [0] * 10 + [2] + [0] * 10
    z = [0] * 5 + [1, 1] + [0] * (len(moves) - 7)
    seen, a, b, z = await run(dut, moves, z, {})
    counts = [s["count"] for s in seen]
    first = RESET_CLOCKS - 1 + 10 + 1          # falling edge where the first edge is driven
    assert counts[first + qm.LATENCY - 1] == 0 and counts[first + qm.LATENCY] == 1
    assert seen[first + qm.LATENCY]["fwd"] == 1 and seen[first + qm.LATENCY]["moved"] == 1
    assert counts[-1] == cpr - 1                # 0 +1 -1 -1 wraps backward
    assert seen[-1]["illegal_count"] == 1
    check(seen, a, b, z, {}, cpr, icw)
    assert sum(s["index"] for s in seen[RESET_CLOCKS:]) == 1
    check(seen, a, b, z, {}, cpr, icw)


@cocotb.test()
async def random_motion_with_wraps(dut) -> None:
    """Random profiles with reversals, speed changes, illegal jumps, index pulses and
    loads next to both ends of the range, so the count wraps both ways."""
    cpr, icw = params()
    rng = random.Random(cpr * 7 + icw)
    clocks = 12000
    moves = motion(rng, clocks)
    z = index_pulses(rng, clocks)
    loads = {RESET_CLOCKS + 2: cpr - 3}
    for f in range(RESET_CLOCKS + 1500, RESET_CLOCKS + clocks - 20, 1500):
        loads[f] = rng.choice((0, 1, 2, cpr - 1, cpr - 2, rng.randrange(cpr)))
    seen, a, b, z = await run(dut, moves, z, loads)
    check(seen, a, b, z, loads, cpr, icw)
    counts = [s["count"] for s in seen]
    wraps_fwd = sum(1 for x, y in zip(counts, counts[1:], strict=False) if x == cpr - 1 and y == 0)
    wraps_bwd = sum(1 for x, y in zip(counts, counts[1:], strict=False) if x == 0 and y == cpr - 1)
    assert wraps_fwd and wraps_bwd, (wraps_fwd, wraps_bwd)
    assert seen[-1]["illegal_count"] > 0


@cocotb.test()
async def full_turns_fast(dut) -> None:
    """Top speed (one edge per clock) forward for more than a turn of a small CPR, then
    back; many illegal jumps (the counter saturates when ICW is small)."""
    cpr, icw = params()
    rng = random.Random(5)
    turn = min(cpr, 3000)
    moves = [1] * (turn + 50) + [0] * 3 + [-1] * (turn + 80)
    moves += [2, 0, 0] * 40 + motion(rng, 2000, p_illegal=0.02)
    z = index_pulses(rng, len(moves))
    loads = {RESET_CLOCKS + 1: cpr - turn // 2}
    seen, a, b, z = await run(dut, moves, z, loads)
    check(seen, a, b, z, loads, cpr, icw)
    if icw <= 6:
        assert seen[-1]["illegal_count"] == (1 << icw) - 1


def test_model_definition() -> None:
    """The model alone: N forward edges add N (mod CPR), the same backward take it away,
    an illegal jump keeps the count, decode_pins is decode delayed by LATENCY."""
    rng = random.Random(9)
    for cpr in (1001, 460800, 4):
        for _ in range(20):
            c0, n = rng.randrange(cpr), rng.randrange(1, 3000)
            a, b = qm.waveform([1] * n + [2] + [-1] * (n + 5))
            d = qm.decode(a, b, cpr, c0, icw=2)
            assert d.count[n] == (c0 + n) % cpr and d.count[n + 1] == d.count[n]
            assert d.count[-1] == (c0 - 5) % cpr
            assert d.illegal_count[-1] == 1 and sum(d.fwd) == n and sum(d.bwd) == n + 5
            raw = qm.decode_pins(a, b, cpr, c0)
            assert raw.count[qm.LATENCY:] == d.count[: len(d.count) - qm.LATENCY]
    # the forward sequence is 00 -> 10 -> 11 -> 01 (A leads B)
    assert [qm.ab_of_phase(p) for p in range(5)] == [(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)]


@pytest.mark.parametrize("params", [{}, {"CPR": 1001, "ICW": 4}], ids=["default", "cpr1001"])
def test_quad_decoder(sim: str, params: dict) -> None:
    run_block(sim, "quad_decoder", rtl_sources("quad_decoder", "sync_ff"),
              test_module="test_quad_decoder", parameters=params)
