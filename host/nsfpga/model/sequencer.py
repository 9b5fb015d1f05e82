# SPDX-License-Identifier: Apache-2.0
"""Model of the target arithmetic of ``rtl/sequencer.v``.

Position i (0-based) of a seek that starts at encoder count c0 has the target count

    floor(c0 + i * (STEP_INT + STEP_FRAC / 2^32) + 1/2) mod CPR,

and the host programs STEP_INT + STEP_FRAC / 2^32 = CPR / n (the fraction rounded to the
nearest 2^-32), so any n works, odd ones and those that do not divide CPR included. The
RTL gets there with an accumulator T = c0 * 2^32 + 2^31 to which each step adds
STEP_INT * 2^32 + STEP_FRAC modulo CPR * 2^32; the target is T >> 32.
"""

from __future__ import annotations

from fractions import Fraction
from math import floor

FRAC_BITS = 32


def targets(c0: int, npos: int, step_int: int, step_frac: int, cpr: int) -> list[int]:
    """Target counts of positions 0..npos-1 (exact rational arithmetic)."""
    if not 0 <= c0 < cpr:
        raise ValueError("c0 out of range")
    if not 0 <= step_frac < 1 << FRAC_BITS:
        raise ValueError("step_frac out of range")
    step = step_int + Fraction(step_frac, 1 << FRAC_BITS)
    half = Fraction(1, 2)
    return [floor(c0 + i * step + half) % cpr for i in range(npos)]


def targets_accumulator(c0: int, npos: int, step_int: int, step_frac: int,
                        cpr: int) -> list[int]:
    """The same targets the way the RTL computes them (integer accumulator)."""
    mod = cpr << FRAC_BITS
    t = (c0 << FRAC_BITS) + (1 << (FRAC_BITS - 1))
    inc = (step_int << FRAC_BITS) + step_frac
    out = []
    for _ in range(npos):
        out.append(t >> FRAC_BITS)
        t = (t + inc) % mod
    return out


def step_registers(cpr: int, npos: int) -> tuple[int, int]:
    """(STEP_INT, STEP_FRAC) = CPR / npos, the fraction rounded to nearest (ties up)."""
    if npos < 1:
        raise ValueError("npos must be >= 1")
    q, r = divmod(cpr, npos)
    frac = (2 * (r << FRAC_BITS) + npos) // (2 * npos)   # round(r * 2^32 / npos)
    if frac >> FRAC_BITS:                                 # cannot happen for npos <= 2^31
        q, frac = q + 1, frac - (1 << FRAC_BITS)
    return q, frac


def arrived(target: int, count: int, cpr: int) -> bool:
    """The sequencer's in-place test: d = (target - count) mod CPR is 0 or >= CPR/2."""
    d = (target - count) % cpr
    return d == 0 or 2 * d >= cpr


# ------------------------------------------------------------------ static recording
INDEX_BITS = 16  # the record's index field: a static window's number mod 2^16


def static_tags(record_edge: int, ends: list[int], moved: list[int],
                events: list[int]) -> list[tuple[int, int]]:
    """The tag (index, flags) of each window of a static recording, by the definition.

    ``record_edge`` is the clock edge that took the record command, ``ends`` the edges with
    each window's last sample (increasing), ``moved`` and ``events`` the encoder's moved
    level and the event bits (bit 0 illegal transition, bit 1 index error, bit 2 ADC
    overrun) at every edge. Window k's index is k mod 2^16; its flags are MOVED (bit 0) and
    the events (bits 1..3) over the edges from the previous window's end (window 0: from
    the record edge, MOVED from the edge after it) up to the edge before its own end, so
    each edge's events belong to exactly one window."""
    out = []
    lo = record_edge
    for k, e in enumerate(ends):
        if e <= lo:
            raise ValueError("window ends must follow the record edge and increase")
        ev = 0
        mv = 0
        for x in range(lo, e):
            ev |= events[x]
            if k > 0 or x > record_edge:
                mv |= moved[x]
        out.append((k % (1 << INDEX_BITS), (ev & 0b111) << 1 | mv))
        lo = e
    return out
