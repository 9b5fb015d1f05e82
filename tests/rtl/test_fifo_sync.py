"""fifo_sync against a Python deque: random valid/ready/clear patterns, clock by clock."""

from __future__ import annotations

import json
import os
import random
from collections import Counter, deque

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge

from hdl_runner import rtl_sources, run_block


def params() -> tuple[int, int]:
    p = json.loads(os.environ.get("NSFPGA_PARAMS", "{}"))
    return int(p.get("W", 32)), int(p.get("DEPTH", 16))


# (probability of a new word at the source, of ready at the sink, of clear) per phase
PHASES = [(0.9, 0.2, 0.0), (0.2, 0.9, 0.0), (0.5, 0.5, 0.0), (1.0, 1.0, 0.0),
          (0.7, 0.7, 0.02), (0.95, 0.05, 0.0), (0.0, 1.0, 0.0)]


@cocotb.test()
async def random_traffic(dut) -> None:
    """Level, valid, ready and the head word match the model every clock."""
    w, depth = params()
    rng = random.Random(41 + w * 100 + depth)
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.s_axis_tvalid.value = 0
    dut.s_axis_tdata.value = 0
    dut.m_axis_tready.value = 0
    dut.clear.value = 0
    dut.rst.value = 1
    await ClockCycles(dut.clk, 3)
    await FallingEdge(dut.clk)
    dut.rst.value = 0

    model: deque[int] = deque()
    seen: Counter = Counter()
    src = None                         # word offered and held until it is taken
    for phase in range(3 * len(PHASES)):
        p_src, p_ready, p_clear = PHASES[phase % len(PHASES)]
        for _ in range(150 + 10 * depth):
            await FallingEdge(dut.clk)
            level = int(dut.level.value)
            t_valid = int(dut.m_axis_tvalid.value)
            s_ready = int(dut.s_axis_tready.value)
            assert level == len(model), f"level {level}, model {len(model)}"
            assert t_valid == (len(model) > 0)
            assert s_ready == (len(model) < depth)
            if model:
                assert int(dut.m_axis_tdata.value) == model[0]
            if src is None and rng.random() < p_src:
                src = rng.randrange(1 << w)
            ready = int(rng.random() < p_ready)
            clear = int(rng.random() < p_clear)
            dut.s_axis_tvalid.value = int(src is not None)
            dut.s_axis_tdata.value = rng.randrange(1 << w) if src is None else src
            dut.m_axis_tready.value = ready
            dut.clear.value = clear
            push = src is not None and s_ready
            pop = t_valid and ready
            seen["full"] += len(model) == depth
            seen["empty"] += not model
            seen["both"] += push and pop
            seen["full_pop"] += pop and len(model) == depth and src is not None
            if clear:
                seen["clear"] += bool(model)
                model.clear()
            else:
                if pop:
                    model.popleft()
                if push:
                    model.append(src)
            if push:
                src = None
    for key in ("full", "empty", "both", "full_pop", "clear"):
        assert seen[key] > 0, seen


@pytest.mark.parametrize("w,depth", [(8, 4), (32, 16), (5, 2)])
def test_fifo_sync(sim: str, w: int, depth: int) -> None:
    run_block(sim, "fifo_sync", rtl_sources("fifo_sync"), test_module="test_fifo_sync",
              parameters={"W": w, "DEPTH": depth})
