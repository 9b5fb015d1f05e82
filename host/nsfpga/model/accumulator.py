"""Model of rtl/seek_accumulator.v: CORDIC Fourier sums of one seek and the heading.

Each record's window sum S is rotated as (S << G, 0) by its angle theta in the CORDIC of
width CWID = SW + G + 4 + PW; X, Y accumulate the outputs; the same CORDIC then vectors
(X, Y) into heading = atan2(Y, X) (u32 turn fraction) and magnitude = K |(X, Y)|.
At most 2^PW records are accumulated; later ones are dropped and flag overflow.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from nsfpga.model.cordic import ROTATE, VECTOR, cordic, cordic_array


def widths(sw: int, g: int, pw: int) -> tuple[int, int]:
    """(XW, CWID): accumulator width SW + G + 2 + PW and CORDIC width XW + 2."""
    xw = sw + g + 2 + pw
    return xw, xw + 2


def accumulate(angles: Iterable[int], sums: Iterable[int], sw: int = 44, g: int = 16,
               pw: int = 12, iters: int = 30) -> dict[str, int | bool]:
    """Accumulate one seek and vector it.

    Returns dict(acc_x, acc_y, n, heading, magnitude, overflow); angles are u32 turn
    fractions, sums signed SW-bit integers.
    """
    _, cwid = widths(sw, g, pw)
    theta = [int(t) for t in angles]
    s = [int(v) for v in sums]
    if len(theta) != len(s):
        raise ValueError("angles and sums differ in length")
    lo, hi = -(1 << (sw - 1)), 1 << (sw - 1)
    if not all(lo <= v < hi for v in s):
        raise ValueError(f"a window sum does not fit in {sw} bits")
    overflow = len(s) > (1 << pw)
    theta, s = theta[: 1 << pw], s[: 1 << pw]
    if s:
        shifted = np.array([v << g for v in s], dtype=object)
        zeros = np.zeros(len(s), dtype=object)
        x, y, _ = cordic_array(ROTATE, shifted, zeros, np.array(theta, dtype=object), cwid, iters)
        acc_x, acc_y = sum(x.tolist()), sum(y.tolist())
    else:
        acc_x = acc_y = 0
    magnitude, _, heading = cordic(VECTOR, acc_x, acc_y, 0, cwid, iters)
    return {"acc_x": acc_x, "acc_y": acc_y, "n": len(s), "heading": heading,
            "magnitude": magnitude, "overflow": overflow}
