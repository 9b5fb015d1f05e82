"""Model of ``rtl/window_integrator.v``: exact window sums in Python integers.

A window of N signed DW-bit samples y gives the record (N, S, Q) with S = sum y and
Q = sum y^2. Their widths are chosen so that no N < 2^NW at full scale overflows:

* S is signed, SW = DW + NW bits: |S| <= (2^NW - 1) 2^(DW-1) < 2^(DW+NW-1).
* Q is unsigned, QW = 2 DW - 1 + NW bits: y^2 <= 2^(2 DW - 2) (y = -2^(DW-1)), so
  Q <= (2^NW - 1) 2^(2 DW - 2) < 2^(2 DW - 1 + NW).
"""

from __future__ import annotations

from collections.abc import Iterable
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


def to_signed(value: int, bits: int) -> int:
    """Two's-complement reading of a ``bits``-bit unsigned field."""
    value &= (1 << bits) - 1
    return value - (1 << bits) if value >> (bits - 1) else value


def to_unsigned(value: int, bits: int) -> int:
    """The ``bits``-bit two's-complement field of a signed value (range checked)."""
    if not -(1 << (bits - 1)) <= value < 1 << bits:
        raise ValueError(f"{value} does not fit {bits} bits")
    return value & ((1 << bits) - 1)
