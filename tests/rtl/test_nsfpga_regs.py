# SPDX-License-Identifier: Apache-2.0
"""nsfpga_regs: the register file against the register map generated from regmap/nsfpga.rdl
(host/nsfpga/driver/registers.py): every register's access, reset and fields."""

from __future__ import annotations

import random

import cocotb
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge
from tb import StreamMonitor, params, start_clock

from hdl_runner import rtl_sources, run_block
from nsfpga.driver import regfields as F
from nsfpga.driver import registers as regmap
from nsfpga.model import accumulator as acc_model
from nsfpga.model import bp as bp_model

A = F.ADDR
PARAMS = {"CLK_HZ": 12_345_678, "CPR": 460800, "ADC_FS_UV": 10_000_000}
CW, DW, NW, G, ITER, PW, FW, TSW, WINW = 19, 24, 20, 16, 30, 12, 8, 48, 20
SW, QW = DW + NW, 2 * DW - 1 + NW
XW = SW + G + 2 + PW
MW = XW + 2
BP = bp_model.DEFAULT
RW = max(SW + BP.fo, NW + BP.ow) + 1
# Every parameter a reset_expr or rtl_width of the source names, as nsfpga_regs is built here.
ENV = {**PARAMS, "CW": CW, "DW": DW, "NW": NW, "G": G, "ITER": ITER, "PW": PW, "FW": FW,
       "WINW": WINW,
       "TSW": TSW, "SW": SW, "QW": QW, "XW": XW, "MW": MW, "RW": RW, "ZW": 56, "LW": 5,
       "U": acc_model.default_u(SW, G), "BP_NHW": (BP.nmax + 1).bit_length(),
       **{f"BP_{k.upper()}": getattr(BP, k)
          for k in ("nmax", "xw", "ww", "hf", "hi", "ta", "tf", "ef", "fo", "ow")}}

# The record FIFO word in the generated layout (rtl/nsfpga_record.vh), from the LSB up.
FIELDS = tuple((v.name.split(".", 1)[1], F.eval_expr(v.rtl_width or str(v.width), ENV))
               for v in F.group("record"))


def pack_record(**values: int) -> int:
    """The record FIFO word: the fields of FIELDS from the LSB up (two's complement)."""
    word, pos = 0, 0
    for name, width in FIELDS:
        word |= (values[name] & ((1 << width) - 1)) << pos
        pos += width
    return word


async def reset(dut) -> None:
    start_clock(dut, start_high=True)
    for name in ("reg_wr", "reg_rd", "reg_addr", "reg_wdata", "seq_busy", "seq_done",
                 "seq_timeout", "seq_aborted", "pos_index", "enc_count", "enc_illegal_count",
                 "enc_homed", "enc_index_err_count", "adc_overruns", "adc_last", "rec_valid",
                 "rec_data", "rec_level", "acc_busy", "acc_heading_valid", "acc_overflow",
                 "acc_stats", "acc_x", "acc_y", "acc_nrec", "acc_heading", "acc_magnitude",
                 "bp_busy", "bp_done", "bp_eval_valid", "bp_sat", "bp_eval_y", "bp_peak_angle",
                 "bp_peak_y"):
        getattr(dut, name).value = 0
    dut.rst.value = 1
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    await RisingEdge(dut.clk)


async def read(dut, addr: int) -> int:
    dut.reg_addr.value = addr
    dut.reg_rd.value = 1
    await RisingEdge(dut.clk)
    dut.reg_rd.value = 0
    await RisingEdge(dut.clk)
    await ReadOnly()
    value = int(dut.reg_rdata.value)
    await RisingEdge(dut.clk)
    return value


async def write(dut, addr: int, value: int) -> dict[str, int]:
    """Write; returns the pulse outputs seen the clock after."""
    dut.reg_addr.value = addr
    dut.reg_wdata.value = value
    await ReadOnly()
    writable = int(dut.reg_writable.value)
    await RisingEdge(dut.clk)
    dut.reg_wr.value = 1
    await RisingEdge(dut.clk)
    dut.reg_wr.value = 0
    await ReadOnly()
    pulses = {n: int(getattr(dut, n).value)
              for n in ("ctl_start", "ctl_record", "ctl_abort", "ctl_fifo_clear", "ctl_home",
                        "rec_pop", "ctl_bp_sweep", "ctl_bp_eval", "bp_w_en")}
    pulses["writable"] = writable
    await RisingEdge(dut.clk)
    return pulses


@cocotb.test()
async def identity_and_constants(dut):
    await reset(dut)
    p = params(dut, "CLK_HZ", "CPR", "ADC_FS_UV")
    assert await read(dut, A["ID"]) == regmap.ID_MAGIC
    assert await read(dut, A["VERSION"]) == regmap.VERSION
    assert await read(dut, A["CLK_HZ"]) == p["CLK_HZ"]
    assert await read(dut, A["CPR"]) == p["CPR"]
    assert await read(dut, A["ADC_FS_UV"]) == p["ADC_FS_UV"]
    caps = await read(dut, A["CAPS"])
    assert (caps & 0xFF, caps >> 8 & 0xFF, caps >> 16 & 0xFF, caps >> 24) == (ITER, G, SW, DW)


@cocotb.test()
async def writable_map_matches(dut):
    await reset(dut)
    rng = random.Random(1)
    for addr in range(256):
        dut.reg_addr.value = addr
        await ReadOnly()
        reg = F.BY_ADDR.get(addr)
        expect = reg is not None and reg.access in ("rw", "w")
        assert int(dut.reg_writable.value) == expect, hex(addr)
        await RisingEdge(dut.clk)
    widths = {"NPOS": PW + 1, "STEP_INT": CW, "WINDOW_N": NW, "STEP_HALF": 16,
              "STABLE_CLKS": 16, "ENC_FILTER": FW, "ENC_HOME_VALUE": CW, "ADC_LIMIT": DW,
              "STATIC_WINDOWS": WINW + 1}
    for reg in regmap.REGISTERS:
        if reg.access != "rw" or reg.name.startswith("BP_"):
            continue
        value = rng.getrandbits(32)
        await write(dut, reg.addr, value)
        assert await read(dut, reg.addr) == value & ((1 << widths.get(reg.name, 32)) - 1), \
            reg.name


@cocotb.test()
async def table_access_and_reset(dut):
    """Every register of the generated table, through the RTL: the reset value (a constant or
    reset_expr evaluated for this build), write-only registers read 0, read-only ones ignore
    writes, and each read-write field keeps exactly its bits (its rtl_width where the core
    keeps fewer) and no others."""
    await reset(dut)
    after_reset = {r.name: await read(dut, r.addr) for r in regmap.REGISTERS}
    for reg in regmap.REGISTERS:
        want = F.reset_value(reg.name, ENV)
        if reg.access == "w":
            assert after_reset[reg.name] == 0, reg.name
        elif want is not None:
            assert after_reset[reg.name] == want, (reg.name, hex(after_reset[reg.name]))
    rng = random.Random(6)
    for reg in regmap.REGISTERS:
        if reg.access == "r" and F.reset_value(reg.name, ENV) is not None:
            await write(dut, reg.addr, ~after_reset[reg.name] & 0xFFFFFFFF)
            assert await read(dut, reg.addr) == after_reset[reg.name], reg.name
        if reg.access != "rw" or reg.name in ("BP_HIDDEN", "BP_GRID"):  # clamped: bp_registers
            continue
        keep = 0
        for f in reg.fields:
            bits = F.eval_expr(f.rtl_width, ENV) if f.rtl_width else f.width
            keep |= ((1 << min(bits, f.width)) - 1) << f.lsb
        for value in (0xFFFFFFFF, rng.getrandbits(32), 0):
            await write(dut, reg.addr, value)
            got = await read(dut, reg.addr)
            if any(f.signed for f in reg.fields):  # BP_B2_1: the bits above OW sign-extend
                continue
            assert got == value & keep, (reg.name, hex(value), hex(got))


@cocotb.test()
async def ctrl_pulses(dut):
    await reset(dut)
    for bitname in ("START", "ABORT", "FIFO_CLEAR", "HOME", "BP_SWEEP", "RECORD"):
        mask = F.bit("CTRL", bitname)
        pulses = await write(dut, A["CTRL"], mask)
        key = {"START": "ctl_start", "ABORT": "ctl_abort", "FIFO_CLEAR": "ctl_fifo_clear",
               "HOME": "ctl_home", "BP_SWEEP": "ctl_bp_sweep", "RECORD": "ctl_record"}
        for name, v in pulses.items():
            if name.startswith("ctl_"):
                assert v == (name == key[bitname]), (bitname, name)
        await ReadOnly()
        assert int(dut.ctl_start.value) == 0  # one clock only
        await RisingEdge(dut.clk)


@cocotb.test()
async def status_bits(dut):
    await reset(dut)
    names = {"seq_busy": "BUSY", "seq_done": "DONE", "seq_timeout": "TIMEOUT",
             "seq_aborted": "ABORTED", "acc_heading_valid": "HEADING_VALID",
             "acc_busy": "ACC_BUSY", "acc_overflow": "ACC_OVERFLOW", "enc_homed": "HOMED",
             "bp_busy": "BP_BUSY", "bp_done": "BP_DONE", "bp_eval_valid": "BP_EVAL_VALID",
             "bp_sat": "BP_SAT"}
    for sig, bitname in names.items():
        getattr(dut, sig).value = 1
        assert await read(dut, A["STATUS"]) == F.bit("STATUS", bitname)
        getattr(dut, sig).value = 0


@cocotb.test()
async def record_window_and_pop(dut):
    await reset(dut)
    # the record FIFO's output as this test models it: rec_valid/rec_data (ours) held
    # until the register file pops (rec_pop, its tready)
    fifo = StreamMonitor(dut, valid="rec_valid", ready="rec_pop", payload=["rec_data"],
                         name="record FIFO (rec_valid/rec_pop)")
    rng = random.Random(2)
    for _ in range(20):
        f = {name: rng.getrandbits(width) for name, width in FIELDS}
        f["encoder"] = rng.randrange(460800)
        f["spread"] = rng.randrange(460800)
        f["sum_y"] = rng.randrange(-(1 << (SW - 1)), 1 << (SW - 1))
        f["y_min"] = rng.randrange(-(1 << (DW - 1)), 1 << (DW - 1))
        f["y_max"] = rng.randrange(-(1 << (DW - 1)), 1 << (DW - 1))
        dut.rec_valid.value = 1
        dut.rec_data.value = pack_record(**f)
        w = [await read(dut, A[f"REC_{i}"]) for i in range(regmap.RECORD_WORDS)]
        assert w[0] == f["index"] << 16 | f["flags"]
        assert (w[1], w[2], w[3]) == (f["encoder"], f["spread"], f["n"])
        assert w[4] | w[5] << 32 == f["sum_y"] & ((1 << 64) - 1)
        assert w[6] | w[7] << 32 | w[8] << 64 == f["sum_y2"]
        assert (w[9], w[10]) == (f["y_min"] & 0xFFFFFFFF, f["y_max"] & 0xFFFFFFFF)
        assert (w[11], w[12]) == (f["saturated"], f["out_of_range"])
        assert w[13] | w[14] << 32 == f["tstamp"]
        res = f["residual"] - (1 << RW) if f["residual"] >> (RW - 1) else f["residual"]
        assert w[15] | w[16] << 32 == res & ((1 << 64) - 1)
        wrong = await write(dut, A["REC_POP"], f["index"] ^ 1)
        assert wrong["rec_pop"] == 0
        right = await write(dut, A["REC_POP"], f["index"])
        assert right["rec_pop"] == 1
    dut.rec_valid.value = 0
    assert (await write(dut, A["REC_POP"], 0))["rec_pop"] == 0
    assert fifo.beats == 20 and fifo.stalls > 0


@cocotb.test()
async def counters(dut):
    await reset(dut)
    dut.enc_index_err_count.value = 0x1234
    dut.adc_overruns.value = 0xBEEF
    dut.enc_illegal_count.value = 0x77
    assert await read(dut, A["ENC_INDEX_ERR"]) == 0x1234
    assert await read(dut, A["ADC_OVERRUNS"]) == 0xBEEF
    assert await read(dut, A["ENC_ILLEGAL"]) == 0x77


@cocotb.test()
async def accumulator_words(dut):
    await reset(dut)
    rng = random.Random(3)
    for _ in range(10):
        x = rng.randrange(-(1 << (XW - 1)), 1 << (XW - 1))
        y = rng.randrange(-(1 << (XW - 1)), 1 << (XW - 1))
        m = rng.getrandbits(MW)
        dut.acc_x.value = x & ((1 << XW) - 1)
        dut.acc_y.value = y & ((1 << XW) - 1)
        dut.acc_magnitude.value = m
        dut.acc_heading.value = h = rng.getrandbits(32)
        dut.acc_nrec.value = n = rng.getrandbits(PW + 1)
        w = [await read(dut, A["ACC_X0"] + i) for i in range(11)]
        join = [w[0] | w[1] << 32 | w[2] << 64, w[3] | w[4] << 32 | w[5] << 64]
        assert join[0] == x & ((1 << 96) - 1) and join[1] == y & ((1 << 96) - 1)
        assert w[6] == n and w[7] == h
        assert w[8] | w[9] << 32 | w[10] << 64 == m


@cocotb.test()
async def stat_words(dut):
    """The accumulator's stats bus reads back field by field, sign-extended."""
    await reset(dut)
    rng = random.Random(4)
    w = acc_model.stat_widths(SW, G, PW)
    for _ in range(5):
        res = {f: rng.randrange(-(1 << (w[f] - 1)), 1 << (w[f] - 1))
               for f in acc_model.STAT_FIELDS}
        dut.acc_stats.value = acc_model.pack_stats(res, SW, G, PW)
        for value in F.group("stat"):
            words = {a: await read(dut, a) for a in F.value_addresses([value])}
            field = value.name.split(".", 1)[1]
            assert F.join_value(value, words) == res[field], field
    caps2 = await read(dut, A["CAPS2"])
    assert (caps2 & 0xFF, caps2 >> 8 & 0xFF) == (acc_model.default_u(SW, G), PW)


@cocotb.test()
async def bp_registers(dut):
    """BP configuration, weight writes, evaluation pulses and the network's read-back words."""
    await reset(dut)
    rng = random.Random(5)
    c1, c2, c3 = [await read(dut, A[n]) for n in ("BP_CAPS", "BP_CAPS2", "BP_CAPS3")]
    assert (c1 & 0xFF, c1 >> 8 & 0xFF, c1 >> 16 & 0xFF, c1 >> 24) == (BP.nmax, BP.ww, BP.xw,
                                                                      BP.ow)
    assert (c2 & 0xFF, c2 >> 8 & 0xFF, c2 >> 16 & 0xFF, c2 >> 24) == (BP.hf, BP.tf, BP.fo,
                                                                      BP.ef)
    assert (c3 & 0xFF, c3 >> 8 & 0xFF) == (BP.ta, BP.hi)
    assert await read(dut, A["BP_GRID"]) == PW
    for value, expect in ((0, 0), (5, 5), (BP.nmax, BP.nmax), (BP.nmax + 1, BP.nmax),
                          (0xFFFFFFFF, BP.nmax)):
        await write(dut, A["BP_HIDDEN"], value)
        assert await read(dut, A["BP_HIDDEN"]) == expect
    for value, expect in ((0, 1), (1, 1), (7, 7), (PW, PW), (PW + 1, PW), (31, PW)):
        await write(dut, A["BP_GRID"], value)
        assert await read(dut, A["BP_GRID"]) == expect
    for _ in range(5):
        sh1, sh2 = rng.randrange(64), rng.randrange(64)
        await write(dut, A["BP_SHIFT"], sh2 << 8 | sh1 | 0xFFFF0000 | 0xC0C0)
        assert await read(dut, A["BP_SHIFT"]) == sh2 << 8 | sh1
        assert (int(dut.cfg_bp_sh1.value), int(dut.cfg_bp_sh2.value)) == (sh1, sh2)
        b2 = rng.randrange(-(1 << (BP.ow - 1)), 1 << (BP.ow - 1))
        await write(dut, A["BP_B2_0"], b2 & 0xFFFFFFFF)
        await write(dut, A["BP_B2_1"], (b2 >> 32) & 0xFFFFFFFF)
        got = await read(dut, A["BP_B2_0"]) | await read(dut, A["BP_B2_1"]) << 32
        assert got == b2 & ((1 << 64) - 1)
        assert dut.cfg_bp_b2.value.to_signed() == b2
    for _ in range(8):
        addr, value = rng.randrange(4 * BP.nmax), rng.getrandbits(BP.ww)
        pulses = await write(dut, A["BP_WEIGHT"], addr << 24 | value)
        assert pulses["bp_w_en"] == 1
        assert (int(dut.bp_w_addr.value), int(dut.bp_w_data.value)) == (addr, value)
        pulses = await write(dut, A["BP_EVAL"], angle := rng.getrandbits(32))
        assert pulses["ctl_bp_eval"] == 1 and pulses["bp_w_en"] == 0
        assert int(dut.bp_eval_angle.value) == angle
    for _ in range(5):
        y = rng.randrange(-(1 << (BP.ow - 1)), 1 << (BP.ow - 1))
        peak = rng.randrange(-(1 << (BP.ow - 1)), 1 << (BP.ow - 1))
        dut.bp_eval_y.value = y & ((1 << BP.ow) - 1)
        dut.bp_peak_y.value = peak & ((1 << BP.ow) - 1)
        dut.bp_peak_angle.value = pa = rng.getrandbits(32)
        out = await read(dut, A["BP_OUT_0"]) | await read(dut, A["BP_OUT_1"]) << 32
        assert out == y & ((1 << 64) - 1)
        got = await read(dut, A["BP_PEAK_0"]) | await read(dut, A["BP_PEAK_1"]) << 32
        assert got == peak & ((1 << 64) - 1)
        assert await read(dut, A["BP_PEAK_ANGLE"]) == pa


def test_nsfpga_regs(sim: str) -> None:
    run_block(sim, "nsfpga_regs", rtl_sources("nsfpga_regs"), "test_nsfpga_regs",
              parameters=PARAMS)
