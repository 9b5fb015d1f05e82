# SPDX-License-Identifier: Apache-2.0
"""Model of ``rtl/window_integrator.v``: exact window records in Python integers.

A window of N signed DW-bit samples y gives the record (N, S, Q) with S = sum y and
Q = sum y^2 (:func:`window`), and the full record (:func:`instrument_window`) adds min,
max, the saturated and out-of-range counts, the time stamp, the encoder count at the
centre and the encoder spread. The sum widths are chosen so that no N < 2^NW at full
scale overflows:

* S is signed, SW = DW + NW bits: |S| <= (2^NW - 1) 2^(DW-1) < 2^(DW+NW-1).
* Q is unsigned, QW = 2 DW - 1 + NW bits: y^2 <= 2^(2 DW - 2) (y = -2^(DW-1)), so
  Q <= (2^NW - 1) 2^(2 DW - 2) < 2^(2 DW - 1 + NW).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass


def sum_width(dw: int, nw: int) -> int:
    """SW: bits of the signed window sum."""
    return dw + nw


def sumsq_width(dw: int, nw: int) -> int:
    """QW: bits of the unsigned window sum of squares."""
    return 2 * dw - 1 + nw


@dataclass(frozen=True)
class WindowRecord:
    n: int
    sum: int      # signed
    sumsq: int    # unsigned
    tag: int = 0


def window(samples: Iterable[int], dw: int = 24, nw: int = 20, tag: int = 0) -> WindowRecord:
    """The record of one window of signed samples (checks ranges; sums are exact)."""
    lo, hi = -(1 << (dw - 1)), (1 << (dw - 1)) - 1
    n = s = q = 0
    for y in samples:
        y = int(y)
        if not lo <= y <= hi:
            raise ValueError(f"sample {y} outside s{dw}")
        n += 1
        s += y
        q += y * y
    if n >= 1 << nw:
        raise ValueError(f"window of {n} samples does not fit u{nw}")
    sw, qw = sum_width(dw, nw), sumsq_width(dw, nw)
    assert -(1 << (sw - 1)) <= s < 1 << (sw - 1)
    assert 0 <= q < 1 << qw
    return WindowRecord(n, s, q, tag)


@dataclass(frozen=True)
class InstrumentRecord:
    n: int
    sum: int       # signed
    sumsq: int     # unsigned
    tag: int
    min: int       # signed; 2^(DW-1) - 1 for N = 0
    max: int       # signed; -2^(DW-1) for N = 0
    sat: int       # samples flagged saturated
    oor: int       # samples out of range
    tstamp: int    # sample counter (mod 2^TSW) at the first sample (at the start for N = 0)
    count: int     # encoder count with sample floor(N/2) (at the start for N = 0)
    spread: int    # max d - min d, d = count_diff(c, c_first, CPR)


def count_width(cpr: int) -> int:
    """CW = clog2(CPR): bits of an encoder count 0 .. CPR-1."""
    return (cpr - 1).bit_length()


def count_diff(c: int, c0: int, cpr: int) -> int:
    """(c - c0) mod CPR as a signed value in (-CPR/2, CPR/2]."""
    d = (c - c0) % cpr
    return d - cpr if 2 * d > cpr else d


def out_of_range(y: int, limit: int) -> bool:
    """y > limit or y < -limit (limit an unsigned magnitude)."""
    return y > limit or y < -limit


def centre_index(n: int) -> int:
    """0-based index of the sample whose encoder count is the record's count."""
    return n // 2


def instrument_window(samples: Sequence[int], sat: Sequence[int], counts: Sequence[int], *,
                      limit: int, cpr: int, tstamp: int, count_at_start: int,
                      dw: int = 24, nw: int = 20, tsw: int = 48,
                      tag: int = 0) -> InstrumentRecord:
    """The full record of one window from its per-sample inputs (y, saturated flag,
    encoder count with each sample). ``tstamp`` is the number of sample beats since
    reset before the first sample (before the start for N = 0); ``count_at_start`` is
    the encoder count at the start (used for N = 0 only)."""
    if not len(samples) == len(sat) == len(counts):
        raise ValueError("samples, sat and counts differ in length")
    if not 0 <= limit < 1 << dw:
        raise ValueError(f"limit {limit} outside u{dw}")
    if not all(0 <= c < cpr for c in [*counts, count_at_start]):
        raise ValueError(f"encoder count outside 0 .. {cpr - 1}")
    base = window(samples, dw, nw, tag)
    ys = [int(y) for y in samples]
    n = base.n
    if n == 0:
        lo, hi = (1 << (dw - 1)) - 1, -(1 << (dw - 1))
        count, spread = count_at_start, 0
    else:
        lo, hi = min(ys), max(ys)
        count = int(counts[centre_index(n)])
        ds = [count_diff(int(c), int(counts[0]), cpr) for c in counts]
        spread = max(ds) - min(ds)
    assert 0 <= spread < 1 << count_width(cpr)
    return InstrumentRecord(
        n=n, sum=base.sum, sumsq=base.sumsq, tag=tag, min=lo, max=hi,
        sat=sum(1 for f in sat if f), oor=sum(1 for y in ys if out_of_range(y, limit)),
        tstamp=tstamp % (1 << tsw), count=count, spread=spread)


def to_signed(value: int, bits: int) -> int:
    """Two's-complement reading of a ``bits``-bit unsigned field."""
    value &= (1 << bits) - 1
    return value - (1 << bits) if value >> (bits - 1) else value


def to_unsigned(value: int, bits: int) -> int:
    """The ``bits``-bit two's-complement field of a signed value (range checked)."""
    if not -(1 << (bits - 1)) <= value < 1 << bits:
        raise ValueError(f"{value} does not fit {bits} bits")
    return value & ((1 << bits) - 1)


# ------------------------------------------------------------------ back-to-back windows
FILL_CLOCKS = 2  # SQ_LAT: a record is on m_axis 2 clocks after its window's last sample


def split_windows(nbeats: int, n: int, nwin: int) -> list[range]:
    """Beat numbers (0-based, counted from the first beat after the start) of each window
    of a start with windows of ``n`` samples, ``nwin`` of them (0 and 1: one), when
    ``nbeats`` beats were taken: window k holds beats k n .. (k + 1) n - 1, back to back,
    and only complete windows count (the beats of one cut short by a stop are in none).
    Every beat is in at most one window; N = 0 gives no window of samples (its record is
    the empty one, made at the start)."""
    if n < 0 or nwin < 0 or nbeats < 0:
        raise ValueError("negative count")
    if n == 0:
        return []
    full = min(max(nwin, 1), nbeats // n)
    return [range(k * n, (k + 1) * n) for k in range(full)]


def window_count(nwin: int, winw: int) -> int:
    """Windows a start gives for cfg_nwin = ``nwin`` (a u(WINW + 1) input): 0 and 1 give
    one, 2^WINW at most; a larger value gives ((nwin - 1) mod 2^WINW) + 1."""
    if not 0 <= nwin < 1 << (winw + 1):
        raise ValueError(f"cfg_nwin {nwin} outside u{winw + 1}")
    return 1 if nwin == 0 else ((nwin - 1) % (1 << winw)) + 1


@dataclass(frozen=True)
class SlotUse:
    """What the output slot did with one window's record (clock numbers as the caller's)."""

    end: int            # the clock of the window's last sample
    kept: bool          # the record went out (False: dropped, the slot was not free)
    accept: int | None  # the clock whose rising edge took it (tvalid && tready)
    gap: bool           # windows were dropped between the previous record kept and this one


def slot_schedule(ends: Sequence[int], ready: Sequence[int], fill: int = FILL_CLOCKS,
                  ) -> list[SlotUse]:
    """The drop rule of the one-record output slot, from its definition.

    ``ends`` are the clocks (increasing) at whose rising edge each window's last sample is
    taken, ``ready`` m_axis_tready at each clock. A kept window that ended at clock e is on
    m_axis from clock e + fill + 1 until the first clock a >= e + fill + 1 with ready (the
    beat). The slot is free at clock t unless a kept record ended before t and leaves at or
    after t (e < t <= a: the clock of the beat itself does not free it); a window whose end
    finds it not free is dropped, and the next record kept says so (gap). A record still
    waiting past the end of ``ready`` has accept None."""
    out: list[SlotUse] = []
    leaves: int | None = -1  # the beat clock of the last record kept (None: never)
    gap = False
    for e in ends:
        if out and e <= out[-1].end:
            raise ValueError("window ends must increase")
        if leaves is None or e <= leaves:  # e > the last kept end, so this is e <= a
            out.append(SlotUse(e, False, None, False))
            gap = True
            continue
        leaves = next((t for t in range(e + fill + 1, len(ready)) if ready[t]), None)
        out.append(SlotUse(e, True, leaves, gap))
        gap = False
    return out


def window_records(samples: Sequence[int], sat: Sequence[int], counts: Sequence[int], *,
                   n: int, nwin: int, limit: int, cpr: int, tstamp: int, count_at_start: int,
                   tags: Sequence[int], dw: int = 24, nw: int = 20, tsw: int = 48,
                   ) -> list[InstrumentRecord]:
    """The records of one start's back-to-back windows (:func:`split_windows`), kept or
    not, from the per-beat inputs of the beats it took (y, saturated flag, encoder count
    with each). ``tstamp`` is the number of beats since reset before the first of them,
    so window k's stamp is tstamp + k n; ``tags`` the tag with each window's last sample
    (with the start for N = 0, which gives the one empty record)."""
    if n == 0:
        return [instrument_window([], [], [], limit=limit, cpr=cpr, tstamp=tstamp,
                                  count_at_start=count_at_start, dw=dw, nw=nw, tsw=tsw,
                                  tag=tags[0])]
    return [instrument_window(samples[r.start:r.stop], sat[r.start:r.stop],
                              counts[r.start:r.stop], limit=limit, cpr=cpr,
                              tstamp=tstamp + r.start, count_at_start=count_at_start,
                              dw=dw, nw=nw, tsw=tsw, tag=tags[k])
            for k, r in enumerate(split_windows(len(samples), n, nwin))]
