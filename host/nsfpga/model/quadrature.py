"""Model of ``rtl/quad_decoder.v``: 4x quadrature decoding, written from the definition.

An incremental encoder's two channels A and B are square waves a quarter period apart.
Going forward (A leads B) the pair ``(A, B)`` runs through 00 -> 10 -> 11 -> 01 -> 00, one
step per count; going backward the same states come in the reverse order. Each state is a
*phase* 0..3 along the forward sequence, and between two samples the phase moves by

* +1 (mod 4): one count forward,
* -1 (mod 4): one count backward,
* 0: no motion,
* 2: both channels changed at once, which a real encoder never does when sampled fast
  enough: an *illegal* transition. The direction is unknown, so the count is kept.

The count is kept modulo CPR (counts per revolution). The index channel Z gives a pulse
on its rising edge.

The decoder sees the pins through a 2-flop synchroniser and registers its outputs, so a
pin change reaches the count :data:`LATENCY` clocks later.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

# (A, B) for each phase 0..3 along the forward sequence 00 -> 10 -> 11 -> 01.
AB_OF_PHASE: tuple[tuple[int, int], ...] = ((0, 0), (1, 0), (1, 1), (0, 1))
PHASE_OF_AB: dict[tuple[int, int], int] = {ab: p for p, ab in enumerate(AB_OF_PHASE)}

#: Clocks from a change on the A/B/Z pins to the decoder's count and pulses: the
#: 2-flop synchroniser plus the output register.
LATENCY = 3


def ab_of_phase(phase: int) -> tuple[int, int]:
    """(A, B) of a quadrature phase (any integer; taken mod 4)."""
    return AB_OF_PHASE[phase % 4]


def phase_of_ab(a: int, b: int) -> int:
    """Phase 0..3 of the pin pair (A, B)."""
    return PHASE_OF_AB[(int(a) & 1, int(b) & 1)]


@dataclass
class Decoded:
    """Per-clock outputs of the decoder (index k: after the transition k-1 -> k)."""

    count: list[int] = field(default_factory=list)
    fwd: list[int] = field(default_factory=list)
    bwd: list[int] = field(default_factory=list)
    illegal: list[int] = field(default_factory=list)
    illegal_count: list[int] = field(default_factory=list)
    index: list[int] = field(default_factory=list)

    @property
    def moved(self) -> list[int]:
        return [f | b for f, b in zip(self.fwd, self.bwd, strict=True)]


def decode(a: Sequence[int], b: Sequence[int], cpr: int, count0: int = 0,
           z: Sequence[int] | None = None, icw: int = 16,
           loads: Mapping[int, int] | None = None,
           illegal_count0: int = 0) -> Decoded:
    """Decode per-clock samples of (A, B) (and Z) as the decoder sees them.

    ``a[k], b[k]`` is the synchronised pin state in clock k. Output k is the state after
    the transition from sample k-1 to sample k; output 0 is the initial state (count0, no
    pulses). ``loads`` maps a clock k to a value the count is loaded with in that clock
    (it overrides that clock's motion; the fwd/bwd pulse is still given).
    ``illegal_count`` saturates at 2**icw - 1.
    """
    if len(a) != len(b):
        raise ValueError("a and b differ in length")
    if z is not None and len(z) != len(a):
        raise ValueError("z differs in length from a")
    if not 0 <= count0 < cpr:
        raise ValueError("count0 out of range")
    loads = dict(loads or {})
    sat = (1 << icw) - 1
    out = Decoded()
    count = count0
    ill = illegal_count0
    for k in range(len(a)):
        f = bk = il = ix = 0
        if k > 0:
            delta = (phase_of_ab(a[k], b[k]) - phase_of_ab(a[k - 1], b[k - 1])) % 4
            if delta == 1:
                f = 1
                count = (count + 1) % cpr
            elif delta == 3:
                bk = 1
                count = (count - 1) % cpr
            elif delta == 2:
                il = 1
                ill = min(ill + 1, sat)
            if z is not None and z[k] and not z[k - 1]:
                ix = 1
        if k in loads:
            if not 0 <= loads[k] < cpr:
                raise ValueError("load value out of range")
            count = loads[k]
        out.count.append(count)
        out.fwd.append(f)
        out.bwd.append(bk)
        out.illegal.append(il)
        out.illegal_count.append(ill)
        out.index.append(ix)
    return out


def decode_pins(a: Sequence[int], b: Sequence[int], cpr: int, count0: int = 0,
                z: Sequence[int] | None = None, icw: int = 16,
                latency: int = LATENCY) -> Decoded:
    """Expected decoder outputs per clock for raw pin samples (one per clock).

    Output k is what the RTL shows ``latency`` clocks after pin sample k was applied
    (the first ``latency`` outputs repeat the initial state), i.e. ``decode`` of the
    same samples delayed by the synchroniser and the output register.
    """
    d = decode(a, b, cpr, count0, z=z, icw=icw)
    out = Decoded()
    for name in ("count", "fwd", "bwd", "illegal", "illegal_count", "index"):
        seq = getattr(d, name)
        first = seq[0] if name in ("count", "illegal_count") else 0
        setattr(out, name, ([first] * latency + seq)[: len(seq)])
    return out


def waveform(moves: Iterable[int], phase0: int = 0) -> tuple[list[int], list[int]]:
    """Pin sequences (A, B) for a sequence of per-clock phase steps.

    Each element of ``moves`` is the change of phase in that clock: 0 (none), +1
    (forward), -1 (backward) or 2 (both channels toggle: an illegal jump). The first
    sample is ``phase0``'s state, before any move.
    """
    phase = phase0
    a, b = [ab_of_phase(phase)[0]], [ab_of_phase(phase)[1]]
    for m in moves:
        if m not in (0, 1, -1, 2, -2):
            raise ValueError(f"bad phase step {m}")
        phase = (phase + m) % 4
        pa, pb = ab_of_phase(phase)
        a.append(pa)
        b.append(pb)
    return a, b
