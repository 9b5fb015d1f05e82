# SPDX-License-Identifier: Apache-2.0
"""Device layer: registers and records of one nsfpga instrument over a transport.

Every request is retried after a lost, late or corrupted reply; the record window is read
without side effects and a record is removed only by writing its index to REC_POP, so a
retry can neither lose nor duplicate a record.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import serial

from nsfpga.driver import protocol, registers
from nsfpga.driver import regfields as F
from nsfpga.driver.transport import discard_input, read_some, write_all
from nsfpga.errors import DeviceError, InputError, ProtocolError
from nsfpga.model import bp

A = F.ADDR


@dataclass(frozen=True)
class DeviceInfo:
    clk_hz: int
    cpr: int
    iterations: int
    guard_bits: int
    sum_width: int
    sample_width: int
    adc_fs_v: float
    version: int
    unit_exp: int = 0  # U: the accumulator's unit vector is 2^U
    position_bits: int = 12
    angle_bits: int = 32

    @property
    def lsb_v(self) -> float:
        """Volts per ADC code."""
        return self.adc_fs_v / 2 ** (self.sample_width - 1)


@dataclass(frozen=True)
class Record:
    """One position: the window of samples taken there (see docs/register-map.md)."""

    index: int
    flags: int
    encoder: int  # count at the window centre
    spread: int  # max - min of the count over the window
    n: int
    sum_y: int
    sum_y2: int
    y_min: int
    y_max: int
    saturated: int
    out_of_range: int
    tstamp: int  # sample counter at the window's first sample
    residual: int = 0  # S 2^FO - N y(theta) against the loaded network (FLAG_RESIDUAL set)


@dataclass(frozen=True)
class Accumulated:
    """The accumulator's sums and the on-chip heading."""

    x: int
    y: int
    n: int
    heading_raw: int
    magnitude: int
    stats: dict[str, int] | None = None  # the exact least-squares sums (STAT_ registers)

    @property
    def heading_deg(self) -> float:
        return self.heading_raw * 360.0 / 2**32


class Device:
    """Register access to one instrument with retries."""

    def __init__(self, link: serial.SerialBase, reply_timeout: float = 0.5, retries: int = 4):
        self.link = link
        self.reply_timeout = reply_timeout
        self.retries = retries
        self._seq = 0
        self._parser = protocol.ReplyParser()

    # -------------------------------------------------------------- transactions
    def _next_seq(self) -> int:
        self._seq = (self._seq + 1) & 0xFF
        return self._seq

    def _transact(self, build: bytes, seq: int) -> bytes:
        last_error = "no reply"
        for _ in range(self.retries):
            self._parser = protocol.ReplyParser()
            discard_input(self.link)
            write_all(self.link, build)
            deadline = time.monotonic() + self.reply_timeout
            while time.monotonic() < deadline:
                data = read_some(self.link)
                if not data:
                    continue
                try:
                    replies = self._parser.feed(data)
                except ProtocolError as exc:
                    last_error = str(exc)
                    break
                for reply in replies:
                    if reply.seq != seq:
                        continue
                    if reply.status != protocol.STATUS_OK:
                        if reply.status == protocol.STATUS_BAD_CRC:
                            last_error = "the device saw a corrupted request"
                            deadline = 0.0
                            break
                        raise DeviceError(
                            f"device refused the request: {protocol.status_name(reply.status)}")
                    return reply.payload
        raise DeviceError(f"device not answering on {self.link.name} ({last_error})")

    def read(self, addr: int, count: int = 1) -> list[int]:
        seq = self._next_seq()
        payload = self._transact(protocol.encode_read(seq, addr, count), seq)
        if len(payload) != 4 * count:
            raise ProtocolError(f"read of {count} words returned {len(payload)} bytes")
        return [int.from_bytes(payload[4 * i:4 * i + 4], "big") for i in range(count)]

    def write(self, addr: int, value: int) -> None:
        seq = self._next_seq()
        self._transact(protocol.encode_write(seq, addr, value & 0xFFFFFFFF), seq)

    def read_reg(self, name: str) -> int:
        return self.read(A[name])[0]

    def write_reg(self, name: str, value: int) -> None:
        self.write(A[name], value)


    def write_checked(self, values: list[tuple[str, int]] | tuple[tuple[str, int], ...]
                      ) -> None:
        """Write each (register, value) and read it back; DeviceError on a mismatch."""
        for name, value in values:
            self.write_reg(name, value)
            if self.read_reg(name) != value:
                raise DeviceError(f"register {name} did not take the value {value}")
    def read_words(self, addrs: list[int]) -> dict[int, int]:
        """The words at these addresses (read in as few READs as cover them), by address."""
        words: dict[int, int] = {}
        for first, count in F.spans(addrs, protocol.MAX_READ_COUNT):
            words.update(zip(range(first, first + count), self.read(first, count),
                             strict=True))
        return words

    def read_values(self, group: str) -> dict[str, int]:
        """Every logical value of a group of the register map (registers.VALUES), by name."""
        return F.join(group, self.read_words(F.value_addresses(F.group(group))))

    # -------------------------------------------------------------- instrument
    def identify(self) -> DeviceInfo:
        info = self.read_values("info")
        magic = info.pop("id")
        if magic != registers.ID_MAGIC:
            raise DeviceError(f"not an nsfpga instrument (ID register reads 0x{magic:08X})")
        return DeviceInfo(adc_fs_v=info.pop("adc_fs_uv") * 1e-6, **info)

    def status(self) -> int:
        return self.read_reg("STATUS")

    def pop_record(self, lean: bool = False) -> Record | None:
        """The oldest record, removed from the FIFO; None when the FIFO is empty.

        lean: read the residual's words only when the record has FLAG_RESIDUAL (a record
        without it reads as residual 0 either way): one READ fewer per record, which a static
        recording's window rate needs."""
        level = A["REC_LEVEL"]
        reads = F.spans([level, *F.value_addresses(F.group("record"))], protocol.MAX_READ_COUNT)
        residual = set(F.value_addresses([F.VALUES["record.residual"]]))
        flags = F.VALUES["record.flags"]
        has_residual = F.bit("REC_0", "FLAG_RESIDUAL")
        words: dict[int, int] = {}
        for first, count in reads:  # the head stays until REC_POP
            span = set(range(first, first + count))
            if lean and words and span <= residual and \
                    not F.join_value(flags, words) & has_residual:
                words.update(dict.fromkeys(span, 0))
                continue
            words.update(zip(range(first, first + count), self.read(first, count),
                             strict=True))
            if words[level] == 0:
                return None
        record = Record(**F.join("record", words))
        self.write_reg("REC_POP", F.encode("REC_POP", INDEX=record.index))
        return record

    def accumulated(self) -> Accumulated:
        return Accumulated(**self.read_values("acc"), stats=self.read_values("stat"))

    # -------------------------------------------------------------- BP network
    def bp_format(self) -> bp.BpFormat:
        """The network formats the core was built with (BP_CAPS .. BP_CAPS3)."""
        words = self.read_words(F.value_addresses(F.group("bp_format")))
        if words[A["BP_CAPS"]] == 0:
            raise DeviceError("this core has no BP network (BP_CAPS reads 0)")
        return bp.BpFormat(**F.join("bp_format", words))

    def load_weights(self, net: bp.QuantNet, verify_angles: int = 4) -> None:
        """Load a quantised network and check it by evaluating it at a few angles.

        The network is checked against the core's formats before anything is written
        (InputError, nothing written). During the load BP_HIDDEN is 0, so no record is
        compared with a half-written network; it is set last.
        """
        fmt = self.bp_format()
        if net.fmt != fmt:
            raise InputError(f"the network is for BP format {net.fmt}, the core has {fmt}")
        try:
            net.validate()
        except ValueError as exc:
            raise InputError(str(exc)) from None
        self.write_reg("BP_HIDDEN", 0)
        for addr, value in net.ram_words():  # a weight is WW bits, two's complement
            self.write_reg("BP_WEIGHT", F.encode("BP_WEIGHT", ADDR=addr,
                                                 VALUE=value & ((1 << fmt.ww) - 1)))
        self.write_reg("BP_SHIFT", F.encode("BP_SHIFT", SH1=net.sh1, SH2=net.sh2))
        for word_addr, word in F.split("bp.b2", net.b2).items():
            self.write(word_addr, word)
        self.write_reg("BP_HIDDEN", net.hidden)
        if self.read_reg("BP_HIDDEN") != net.hidden:
            raise DeviceError("BP_HIDDEN did not take the network size")
        angles = [(k * 0x9E3779B9 + 0x1234567) & 0xFFFFFFFF for k in range(verify_angles)]
        expect, _ = bp.infer(net, angles)
        for angle, want in zip(angles, expect.tolist(), strict=True):
            got, _sat = self.bp_eval(angle)
            if got != want:
                raise DeviceError(f"network check failed at angle 0x{angle:08X}: the core "
                                  f"gives {got}, the model {want}")

    def bp_eval(self, angle: int, timeout: float = 2.0) -> tuple[int, bool]:
        """The network's output at one angle (u32 turn fraction) and its saturated flag."""
        self.write_reg("BP_EVAL", angle & 0xFFFFFFFF)
        valid = F.bit("STATUS", "BP_EVAL_VALID")
        deadline = time.monotonic() + timeout
        while True:
            st = self.status()
            if st & valid:
                break
            if time.monotonic() > deadline:
                raise DeviceError("the network evaluation did not finish")
        out = F.VALUES["bp.out"]
        y = F.join_value(out, self.read_words(F.value_addresses([out])))
        return y, bool(st & F.bit("STATUS", "BP_SAT"))

    def bp_sweep(self, grid_log2: int, timeout: float = 60.0) -> dict:
        """Sweep the network over 2^grid_log2 angles into the accumulator and read the result.

        Returns the accumulator (heading, magnitude, exact sums), the peak grid angle and
        output, and whether an output saturated.
        """
        self.write_reg("BP_GRID", grid_log2)
        self.write_reg("CTRL", F.bit("CTRL", "BP_SWEEP"))
        done = F.bit("STATUS", "BP_DONE") | F.bit("STATUS", "HEADING_VALID")
        deadline = time.monotonic() + timeout
        while True:
            st = self.status()
            if st & done == done and not st & F.bit("STATUS", "ACC_BUSY"):
                break
            if time.monotonic() > deadline:
                raise DeviceError("the network sweep did not finish")
            time.sleep(0.005)
        peak = [F.VALUES["bp.peak_angle"], F.VALUES["bp.peak_y"]]
        words = self.read_words(F.value_addresses(peak))
        peak_angle, peak_y = (F.join_value(v, words) for v in peak)
        return {"acc": self.accumulated(), "grid_log2": self.read_reg("BP_GRID"),
                "peak_angle": peak_angle, "peak_y": peak_y,
                "saturated": bool(st & F.bit("STATUS", "BP_SAT"))}
