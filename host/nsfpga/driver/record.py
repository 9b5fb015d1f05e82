# SPDX-License-Identifier: Apache-2.0
"""The static recording on the device: configure the core for windows back to back, start
it (CTRL.RECORD: the turntable held), collect every window's record until the recording
ends, and account for every window.

The core's records are a seek's (docs/register-map.md, "Static recording"): FLAG_STATIC
set, INDEX the window number mod 2^16, TSTAMP of window k + 1 that of window k plus N. The
host numbers the windows from the time stamps (so a window the core had to drop, while the
host did not keep up, shows as a hole of N samples and in the next record's FLAG_DROPPED)
and writes each record to CSV as it arrives, with its full window number as the index and
its start in instrument seconds as t_s. Fitting (the Allan deviation) is above this layer.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from nsfpga.driver import regfields
from nsfpga.driver.device import Device, DeviceInfo, Record
from nsfpga.driver.seek import FLAG_RESIDUAL
from nsfpga.errors import DeviceError, InputError
from nsfpga.io.records import RecordWriter
from nsfpga.options import MAX_RECORD_WINDOWS

STATUS_BUSY = regfields.bit("STATUS", "BUSY")
STATUS_DONE = regfields.bit("STATUS", "DONE")
STATUS_ABORTED = regfields.bit("STATUS", "ABORTED")
CTRL_RECORD = regfields.bit("CTRL", "RECORD")
CTRL_ABORT = regfields.bit("CTRL", "ABORT")
CTRL_FIFO_CLEAR = regfields.bit("CTRL", "FIFO_CLEAR")
FLAG_STATIC = regfields.bit("REC_0", "FLAG_STATIC")
FLAG_DROPPED = regfields.bit("REC_0", "FLAG_DROPPED")
INDEX_MOD = 1 << regfields.field("REC_0", "INDEX").width
MIN_VERSION = (2, 1)  # the first core with CTRL.RECORD and STATIC_WINDOWS
# One record over the serial link, read lean (Device.pop_record): a READ of 16 words (8
# bytes out, 70 back) and the REC_POP write (11 out, 6 back), 10 bits a byte (8N1).
RECORD_LINK_BITS = 10 * (8 + 70 + 11 + 6)
PROGRESS_EVERY_S = 1.0


@dataclass(frozen=True)
class RecordTiming:
    """A static recording in the core's units: windows of window_samples samples."""

    window_samples: int
    windows: int
    window_s: float  # instrument seconds per window (the records' t_s and the CSV's window_s)
    record_wall_s: float  # how long the host waits for the next record before giving up
    adc_limit: int = 0  # 0: no out-of-range check (the limit is full scale)

    def __post_init__(self) -> None:
        if not 1 <= self.windows <= MAX_RECORD_WINDOWS:
            raise InputError(f"a static recording has 1..{MAX_RECORD_WINDOWS} windows, "
                             f"got {self.windows}")
        if not 1 <= self.window_samples < 2**20:
            raise InputError(f"a window has 1..{2**20 - 1} samples, got "
                             f"{self.window_samples}")


@dataclass
class StaticAcquisition:
    """What one recording on the device gave: the windows received and dropped, how it
    ended."""

    windows: int = 0  # records received (and written)
    dropped: int = 0  # windows the core dropped (holes in the time stamps, or missing at the end)
    complete: bool = False  # the recording ran to its end
    reason: str = ""
    flagged: int = 0  # windows with a flag besides FLAG_STATIC (moved, overrun, saturated, ...)


def link_window_s(baud: int) -> float:
    """Seconds the serial link needs for one record at ``baud`` (8N1): the shortest window
    a real instrument's host can keep up with, before its own latency."""
    return RECORD_LINK_BITS / float(baud)


def check_core(info: DeviceInfo) -> None:
    """DeviceError unless the core has static recording (version 2.1 and later)."""
    major, minor = info.version >> 16, info.version & 0xFFFF
    if (major, minor) < MIN_VERSION:
        raise DeviceError(f"the core (version {major}.{minor}) has no static recording; "
                          f"it needs version {MIN_VERSION[0]}.{MIN_VERSION[1]} or later")


def configure_record(dev: Device, info: DeviceInfo, timing: RecordTiming) -> None:
    """Write the recording's window, window count and ADC limit, each read back."""
    check_core(info)
    dev.write_checked((
        ("WINDOW_N", timing.window_samples),
        ("STATIC_WINDOWS", timing.windows),
        ("ADC_LIMIT", timing.adc_limit or 2 ** (info.sample_width - 1) - 1),
    ))


def run_record(dev: Device, info: DeviceInfo, timing: RecordTiming, writer: RecordWriter,
               progress: Callable[[str], None]) -> StaticAcquisition:
    """Start the recording and collect its records until it ends or stops answering.

    Each record must be a static one, of N samples, on the time-stamp grid of the first
    (window k starts k N samples after window 0) with INDEX = k mod 2^16; anything else
    ends the collection with the reason. Ctrl-C aborts the core's recording and re-raises.
    """
    got = StaticAcquisition()
    n, total = timing.window_samples, timing.windows
    # Twice: records of an earlier, aborted recording that were still on their way to the
    # FIFO when the first clear came are in it by the second.
    dev.write_reg("CTRL", CTRL_FIFO_CLEAR)
    dev.write_reg("CTRL", CTRL_FIFO_CLEAR)
    dev.write_reg("CTRL", CTRL_RECORD)
    t_wall0 = last = time.monotonic()
    said = t_wall0
    t0: int | None = None
    expect = 0  # the next window number
    try:
        while True:
            rec = dev.pop_record(lean=True)
            now = time.monotonic()
            if rec is None:
                status = dev.status()
                if status & STATUS_DONE and not status & STATUS_BUSY:
                    rec = dev.pop_record(lean=True)  # the last records' way to the FIFO
                    if rec is None:
                        if status & STATUS_ABORTED:
                            got.reason = "the recording was aborted"
                            return got
                        got.dropped += total - expect
                        got.complete = True
                        return got
                elif now - last > timing.record_wall_s:
                    got.reason = (f"no record for {timing.record_wall_s:.0f} s: the device "
                                  "stopped measuring")
                    return got
                else:
                    time.sleep(0.002)
                    continue
            last = now
            if t0 is None:
                t0 = rec.tstamp
            why = _check(rec, n, t0, expect, total)
            if why:
                got.reason = why
                return got
            k = (rec.tstamp - t0) // n
            got.dropped += k - expect
            expect = k + 1
            got.windows += 1
            if rec.flags & ~(FLAG_STATIC | FLAG_DROPPED):
                got.flagged += 1
            writer.write(k, rec.encoder, rec.n, rec.sum_y, rec.sum_y2, rec.flags,
                         t_s=k * timing.window_s, spread=rec.spread, y_min=rec.y_min,
                         y_max=rec.y_max, saturated=rec.saturated,
                         out_of_range=rec.out_of_range, tstamp=rec.tstamp,
                         residual=rec.residual if rec.flags & FLAG_RESIDUAL else None)
            if now - said >= PROGRESS_EVERY_S or expect == total:
                said = now
                rate = got.windows / max(now - t_wall0, 1e-9)
                volts = rec.sum_y / rec.n * info.lsb_v
                progress(f"record: window {expect}/{total} "
                         f"({expect * timing.window_s:.0f} of {total * timing.window_s:.0f} s)"
                         f"  gyro {volts:+.6f} V  {got.dropped} dropped  {rate:.0f} windows/s")
    except DeviceError as exc:
        got.reason = str(exc)
        return got
    except KeyboardInterrupt:
        try:
            dev.write_reg("CTRL", CTRL_ABORT)
        except DeviceError:
            pass
        raise


def _check(rec: Record, n: int, t0: int, expect: int, total: int) -> str:
    """Why this record cannot be window ``expect`` or a later one of the recording ('' if it
    can)."""
    if not rec.flags & FLAG_STATIC:
        return f"record {rec.index} is not a static recording's (flags 0x{rec.flags:x})"
    if rec.n != n:
        return f"record {rec.index} has {rec.n} samples where every window has {n}"
    off = rec.tstamp - t0
    k = off // n
    if off % n or k < expect or k >= total:
        return (f"record {rec.index} starts at sample {rec.tstamp}, not on the grid of "
                f"windows {expect}..{total - 1} of {n} samples from {t0}: the windows are not "
                "back to back")
    if rec.index != k % INDEX_MOD:
        return f"record {rec.index} arrived where window {k} (index {k % INDEX_MOD}) was due"
    if k > expect and not rec.flags & FLAG_DROPPED:
        return f"windows {expect}..{k - 1} are missing and record {k} does not say so"
    return ""
