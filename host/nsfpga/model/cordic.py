"""Model of rtl/cordic.v: iterative CORDIC, rotation and vectoring, full circle.

Python ints, the RTL's operations: exact quadrant pre-rotation, then ``iters`` micro-
rotations with floor (arithmetic) shifts and a rounded u32 atan table. The gain
K = prod sqrt(1 + 2^-2i) is not compensated.
"""

from __future__ import annotations

import math

import numpy as np

TURN = 1 << 32
Z_90 = 1 << 30
Z_180 = 1 << 31
Z_270 = 3 << 30
ROTATE = 0
VECTOR = 1


def atan_table(iters: int) -> list[int]:
    """atan_i = round(atan(2^-i) / (2 pi) * 2^32) for i = 0 .. iters-1 (half up)."""
    return [math.floor(math.atan(2.0 ** -i) / (2.0 * math.pi) * TURN + 0.5)
            for i in range(iters)]


def gain(iters: int) -> float:
    """K = prod_{i < iters} sqrt(1 + 2^-2i)."""
    return math.prod(math.sqrt(1.0 + 4.0 ** -i) for i in range(iters))


def _wrap(v: int, width: int) -> int:
    """Two's-complement wrap of v to ``width`` bits."""
    half = 1 << (width - 1)
    return ((v + half) % (1 << width)) - half


def fits(v: int, width: int) -> bool:
    """True when v is a valid CORDIC input for ``width``: it fits in width - 2 signed bits."""
    return -(1 << (width - 3)) <= v < (1 << (width - 3))


def cordic(mode: int, x: int, y: int, z: int, width: int, iters: int) -> tuple[int, int, int]:
    """One CORDIC operation; returns (x, y, z) as the RTL outputs them (x, y signed, z u32).

    mode 0 rotates (x, y) by z (u32 turn fraction); mode 1 vectors: z = atan2(y, x).
    x and y must fit in width - 2 signed bits (checked).
    """
    if not (fits(x, width) and fits(y, width)):
        raise ValueError(f"CORDIC input ({x}, {y}) does not fit in {width - 2} bits")
    table = atan_table(iters)
    z &= TURN - 1
    if mode == ROTATE:
        if Z_90 < z < Z_270:
            x, y, z = -x, -y, (z + Z_180) % TURN
    else:
        if x < 0:
            x, y, z = -x, -y, Z_180
        else:
            z = 0
    for i in range(iters):
        if mode == ROTATE:
            d = 1 if z < Z_180 else -1  # z as signed >= 0
        else:
            d = 1 if y < 0 else -1
        xs, ys = x >> i, y >> i  # floor shifts
        x, y, z = x - d * ys, y + d * xs, (z - d * table[i]) % TURN
        x, y = _wrap(x, width), _wrap(y, width)
    return x, y, z


def cordic_array(mode: int, x: np.ndarray, y: np.ndarray, z: np.ndarray, width: int,
                 iters: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Element-wise :func:`cordic` over arrays (one mode), the same bits.

    Uses int64 when every |input| < 2^60 (then no intermediate reaches 2^62), else Python
    ints in object arrays. Returns (x, y, z) arrays of that dtype.
    """
    xo = np.asarray(x, dtype=object)
    yo = np.asarray(y, dtype=object)
    lo, hi = -(1 << (width - 3)), 1 << (width - 3)
    if xo.size and not all(lo <= int(v) < hi for v in (*xo.ravel(), *yo.ravel())):
        raise ValueError(f"CORDIC input does not fit in {width - 2} bits")
    small = not xo.size or max(abs(int(v)) for v in (*xo.ravel(), *yo.ravel())) < (1 << 60)
    dt = np.int64 if small else object
    x = xo.astype(dt)
    y = yo.astype(dt)
    z = np.asarray(z, dtype=object).astype(np.int64) & (TURN - 1)
    table = atan_table(iters)
    if mode == ROTATE:
        flip = (z > Z_90) & (z < Z_270)
        z = np.where(flip, (z + Z_180) % TURN, z)
    else:
        flip = x < 0
        z = np.where(flip, Z_180, 0).astype(np.int64)
    x = np.where(flip, -x, x)
    y = np.where(flip, -y, y)
    for i in range(iters):
        d = (z < Z_180) if mode == ROTATE else (y < 0)
        xs, ys = x >> i, y >> i
        x, y = np.where(d, x - ys, x + ys), np.where(d, y + xs, y - xs)
        z = np.where(d, z - table[i], z + table[i]) % TURN
    return x, y, z
