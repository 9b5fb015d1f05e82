"""adc_parallel_rx: every word arrives once, in order, 3 clocks after drdy rises.

The testbench plays an ADC: it puts a word on the data pins, raises drdy some clocks
later, keeps the word at least 4 clocks after drdy rose, then puts garbage on the pins.
drdy edges fall at random points inside the clock period (asynchronous pins).
"""

from __future__ import annotations

import json
import os
import random

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, RisingEdge, Timer
from cocotb.utils import get_sim_time

from hdl_runner import rtl_sources, run_block

PERIOD = 10        # ns
LATENCY = 3        # clocks from drdy rising to m_axis_tvalid


def dw() -> int:
    return json.loads(os.environ["NSFPGA_PARAMS"]).get("DW", 24)


async def monitor(dut, out: list, stop: list) -> None:
    while not stop:
        await FallingEdge(dut.clk)
        if dut.m_axis_tvalid.value.is_resolvable and int(dut.m_axis_tvalid.value):
            out.append((get_sim_time("ns"), int(dut.m_axis_tdata.value)))


async def adc(dut, words: list[int], rng: random.Random, rises: list[float],
              min_gap: int) -> None:
    w = dw()
    for word in words:
        # the word goes on the pins 0..3 clocks before drdy rises
        await Timer(rng.randrange(1, PERIOD * 3), unit="ns")
        dut.data.value = word
        await Timer(rng.randrange(1, PERIOD * 3), unit="ns")
        dut.drdy.value = 1
        rises.append(get_sim_time("ns"))
        high = rng.randrange(2 * PERIOD + 1, 8 * PERIOD)
        await Timer(4 * PERIOD + 1, unit="ns")            # word held >= 4 clocks
        dut.data.value = rng.randrange(1 << w)           # then garbage
        await Timer(max(high - 4 * PERIOD - 1, 1), unit="ns")
        dut.drdy.value = 0
        await Timer(rng.randrange(2 * PERIOD + 1, max(min_gap, 2 * PERIOD + 2)), unit="ns")


async def reset(dut) -> None:
    Clock(dut.clk, PERIOD, unit="ns").start(start_high=False)
    dut.rst.value = 1
    dut.drdy.value = 0
    dut.data.value = 0
    for _ in range(5):
        await RisingEdge(dut.clk)
    await FallingEdge(dut.clk)
    dut.rst.value = 0


@cocotb.test()
async def random_words_and_spacing(dut) -> None:
    w = dw()
    rng = random.Random(w)
    await reset(dut)
    words = [-(1 << (w - 1)) & ((1 << w) - 1), (1 << (w - 1)) - 1, 0, (1 << w) - 1]
    words += [rng.randrange(1 << w) for _ in range(400)]
    got: list[int] = []
    stop: list[int] = []
    rises: list[float] = []
    mon = cocotb.start_soon(monitor(dut, got, stop))
    await adc(dut, words, rng, rises, min_gap=15 * PERIOD)
    for _ in range(10):
        await FallingEdge(dut.clk)
    stop.append(1)
    await mon
    assert [word for _, word in got] == words
    # read at a falling edge: 2.5 .. 3.5 clocks after the drdy rise (3 rising edges)
    for (t, _), t_rise in zip(got, rises, strict=True):
        assert 2.5 * PERIOD <= t - t_rise <= 3.5 * PERIOD, (t, t_rise)


@cocotb.test()
async def latency_and_single_pulse(dut) -> None:
    """tvalid is a 1-clock pulse, LATENCY clocks after a drdy rise set up before an edge;
    a drdy held high across reset release gives no word."""
    w = dw()
    await reset(dut)
    await FallingEdge(dut.clk)
    dut.data.value = 0x5A & ((1 << w) - 1)
    await FallingEdge(dut.clk)
    dut.drdy.value = 1
    valid = []
    for _ in range(10):
        await FallingEdge(dut.clk)
        valid.append(int(dut.m_axis_tvalid.value))
    assert valid == [0] * (LATENCY - 1) + [1] + [0] * (10 - LATENCY), valid
    assert int(dut.m_axis_tdata.value) == 0x5A & ((1 << w) - 1)
    # drdy high through a reset: nothing comes out after it
    dut.rst.value = 1
    for _ in range(3):
        await FallingEdge(dut.clk)
    dut.rst.value = 0
    for _ in range(8):
        await FallingEdge(dut.clk)
        assert int(dut.m_axis_tvalid.value) == 0
    dut.drdy.value = 0


@pytest.mark.parametrize("params", [{}, {"DW": 16}], ids=["default", "dw16"])
def test_adc_parallel_rx(sim: str, params: dict) -> None:
    run_block(sim, "adc_parallel_rx", rtl_sources("adc_parallel_rx", "sync_ff"),
              test_module="test_adc_parallel_rx", parameters=params)
