# SPDX-License-Identifier: Apache-2.0
"""The register map has one source, regmap/nsfpga.rdl: every committed output is what the
source generates (the drift test), and the source keeps the conventions the RTL and the host
rely on. That the RTL decodes each register as the table says (access, reset, fields) is
checked by simulation in tests/rtl/test_nsfpga_regs.py, the record layout in
tests/rtl/test_record_window.py."""

from __future__ import annotations

import dataclasses
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from nsfpga.driver import regfields as F
from nsfpga.driver import registers as R
from nsfpga.driver.device import Accumulated, DeviceInfo, Record
from nsfpga.model import accumulator, bp

ROOT = Path(__file__).resolve().parents[2]


def _generator():
    spec = importlib.util.spec_from_file_location("regmap_tool", ROOT / "tools" / "regmap.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    sys.modules["regmap_tool"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_committed_outputs_are_what_the_source_generates(tmp_path: Path) -> None:
    """make regmap's outputs, regenerated from the RDL into a temp folder, equal the
    committed files byte for byte (the Verilog includes, the Python table, the doc, the C
    headers, the IP-XACT)."""
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "regmap.py"), "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    outputs = _generator().OUTPUTS
    assert len(outputs) == 8
    stale = [rel for rel in outputs
             if (tmp_path / rel).read_bytes() != (ROOT / rel).read_bytes()]
    assert not stale, f"{stale} differ from what regmap/nsfpga.rdl generates: run make regmap"


def test_drift_is_caught(tmp_path: Path) -> None:
    """An edit of the source changes the outputs (the drift test would fail)."""
    gen = _generator()
    src = (ROOT / "regmap" / "nsfpga.rdl").read_text()
    edited = tmp_path / "nsfpga.rdl"
    edited.write_text(src.replace("FLAG_DROPPED[9:9]", "FLAG_DROPPED[10:10]")
                      .replace("FLAGS_SPARE[15:10]", "FLAGS_SPARE[15:11]"))
    gen.generate(tmp_path / "out", edited)
    changed = [rel for rel in gen.OUTPUTS
               if (tmp_path / "out" / rel).read_bytes() != (ROOT / rel).read_bytes()]
    assert "rtl/nsfpga_regmap.vh" in changed and "host/nsfpga/driver/registers.py" in changed
    assert "regmap/nsfpga_regs.h" in changed and "docs/register-map.md" in changed


def test_source_conventions_are_enforced(tmp_path: Path) -> None:
    gen = _generator()
    src = (ROOT / "regmap" / "nsfpga.rdl").read_text()
    bad = tmp_path / "bad.rdl"
    bad.write_text(src.replace("REC_5 @ 4 * 0x46", "REC_5 @ 4 * 0x7E"))
    with pytest.raises(gen.RegmapError, match="contiguous"):
        gen.load(bad)
    bad.write_text(src.replace('value = "record.sum_y"; is_signed = true; rtl_width = "SW"; '
                               '} SUM_Y[31:0];\n    } REC_5',
                               'value = "record.sum_y"; rtl_width = "SW"; } SUM_Y[31:0];\n'
                               '    } REC_5'))
    with pytest.raises(gen.RegmapError, match="is_signed"):
        gen.load(bad)


def test_addresses_unique_and_in_range() -> None:
    addrs = [r.addr for r in R.REGISTERS]
    assert len(addrs) == len(set(addrs)) == len({r.name for r in R.REGISTERS})
    assert all(0 <= a < R.NREGS for a in addrs)
    assert R.NREGS == 128
    rec = F.value_addresses(F.group("record"))
    assert rec == list(range(F.ADDR["REC_0"], F.ADDR["REC_0"] + R.RECORD_WORDS))
    assert F.ADDR["REC_0"] == F.ADDR["REC_LEVEL"] + 1 and R.RECORD_WORDS == 17
    for r in R.REGISTERS:
        bits = 0
        for f in r.fields:
            assert 0 <= f.lsb and f.lsb + f.width <= 32, (r.name, f.name)
            assert not bits & F.mask(f), (r.name, f.name)
            bits |= F.mask(f)
    assert R.ID_MAGIC == 0x4E534647 and R.VERSION == 0x00020001


def test_the_addresses_and_bits_of_the_map_before_the_rdl() -> None:
    """A sample of the map as it was when the RDL replaced the hand-written table."""
    want = {"ID": 0x00, "CAPS": 0x04, "ADC_FS_UV": 0x05, "CAPS2": 0x07, "CTRL": 0x08,
            "STATUS": 0x09, "ADC_LIMIT": 0x1A, "REC_POP": 0x21, "BP_CAPS": 0x22,
            "BP_WEIGHT": 0x29, "BP_PEAK_0": 0x2F, "ACC_X0": 0x30, "MAG2": 0x3A,
            "BP_PEAK_1": 0x3B, "REC_LEVEL": 0x40, "REC_16": 0x51, "STAT_SUM_S_0": 0x52,
            "STAT_S4_2": 0x71}
    assert {n: F.ADDR[n] for n in want} == want
    assert F.bit("CTRL", "BP_SWEEP") == 1 << 4 and F.bit("STATUS", "BP_SAT") == 1 << 11
    assert F.bit("REC_0", "FLAG_BP_SAT") == 1 << 7 and F.bit("REC_0", "INDEX") == 0xFFFF0000
    assert F.bit("BP_WEIGHT", "ADDR") == 0xFF000000 and F.bit("BP_SHIFT", "SH2") == 0x3F00
    assert [F.ADDR[r] for r, _ in F.VALUES["bp.peak_y"].parts] == [0x2F, 0x3B]


def test_groups_are_the_hosts_dataclasses() -> None:
    """Every group the device decodes names exactly the fields of the dataclass it fills."""
    names = {g: [v.name.split(".", 1)[1] for v in F.group(g)]
             for g in ("record", "info", "acc", "stat", "bp_format")}
    assert set(names["record"]) == {f.name for f in dataclasses.fields(Record)}
    assert names["record"][:3] == ["flags", "index", "encoder"]  # flags below index in REC_0
    info = {f.name for f in dataclasses.fields(DeviceInfo)} - {"adc_fs_v"}
    assert set(names["info"]) == info | {"id", "adc_fs_uv"}
    acc = {f.name for f in dataclasses.fields(Accumulated)} - {"stats"}
    assert set(names["acc"]) == acc
    assert names["stat"] == list(accumulator.STAT_FIELDS)
    assert set(names["bp_format"]) == {f.name for f in dataclasses.fields(bp.BpFormat)}
    rec = F.VALUES["record.flags"]
    assert rec.width == 16 and all(r == "REC_0" for r, _ in rec.parts)


def test_decode_join_split_round_trip() -> None:
    words = {a: 0 for a in F.value_addresses(F.group("record"))}
    for addr, word in F.split("record.sum_y", -3).items():
        words[addr] |= word
    for addr, word in F.split("record.index", 0x1234).items():
        words[addr] |= word
    for addr, word in F.split("record.flags", 0x41).items():
        words[addr] |= word
    got = F.join("record", words)
    assert got["sum_y"] == -3 and got["index"] == 0x1234 and got["flags"] == 0x41
    assert words[F.ADDR["REC_0"]] == 0x12340041
    assert F.decode("BP_SHIFT", F.encode("BP_SHIFT", SH1=5, SH2=63)) == {"SH1": 5, "SH2": 63}
    assert F.decode("ADC_LAST", 0xFFFFFFFE) == {"SAMPLE": -2}
    with pytest.raises(ValueError):
        F.encode("BP_SHIFT", SH1=64)
    assert F.eval_expr("CLK_HZ / 2 * 5", {"CLK_HZ": 12_345_678}) == 30_864_195
    assert F.spans([0x2E, 0x2F, 0x3B], 16) == [(0x2E, 14)]
    assert F.spans(range(0x40, 0x52), 16) == [(0x40, 16), (0x50, 2)]


def test_generated_python_needs_no_systemrdl() -> None:
    text = (ROOT / "host" / "nsfpga" / "driver" / "registers.py").read_text()
    assert "systemrdl" not in text and "import" in text
    assert "import systemrdl" not in (ROOT / "host" / "nsfpga" / "driver" / "regfields.py") \
        .read_text()
