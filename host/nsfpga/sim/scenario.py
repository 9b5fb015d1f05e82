# SPDX-License-Identifier: Apache-2.0
"""Scenarios: the simulated world (site, gyro, turntable, encoder) in a TOML file.

A scenario says what the simulated instrument simulates (docs/scenarios.md has every key,
its unit and range, the models and their signs). Shipped scenarios live in
``nsfpga/sim/scenarios/*.toml`` and are named by their file's stem (``paper``,
``nav-fog``, ...); :func:`load_scenario` takes such a name or the path of a TOML file. A
key a file leaves out takes the ``paper`` scenario's value (today's ideal world). A bad
file raises one line of :class:`~nsfpga.errors.InputError` naming the file, the section and
the key.

:meth:`Scenario.plant_args` turns a scenario into the plant's options. The paper scenario's
literals are chosen so that the plant gets exactly the doubles of the historic simulator
(3.23 V of Earth-rate amplitude at 45 degrees, 2.1 mV of white noise per window mean), so
its records are bit for bit those of before scenarios existed.
"""

from __future__ import annotations

import math
import numbers
import os
import tomllib
from dataclasses import dataclass, field, fields, replace
from importlib import resources
from pathlib import Path
from typing import Any

from nsfpga.errors import InputError

EARTH_RATE_RAD_S = 7.292115e-5
EARTH_RATE_DEG_H = EARTH_RATE_RAD_S * 180.0 / math.pi * 3600.0  # 15.041 deg/h
DEFAULT_SCENARIO = "paper"
FLICKER_TMIN_WINDOWS = 0.1  # the flicker band's shortest time constant, in windows
FLICKER_TMAX_S = 1.0e7      # and its longest (about 4 months)

# The paper scenario's gyro, chosen so that scale x Omega x cos(45 deg) is 3.23 V and the
# white noise of a 0.5 s window mean is 2.1 mV exactly, in the arithmetic of
# Scenario.amplitude_v and Scenario.noise_mv (tests/host/test_scenario.py checks both).
PAPER_SCALE_V_PER_DEG_H = 0.30369586440267216
PAPER_ARW_DEG_RT_H = 8.149184839973543e-05


@dataclass(frozen=True)
class Site:
    """Where the instrument stands and the truth it should find."""

    latitude_deg: float = 45.0
    heading_deg: float = 194.9167  # of the encoder zero: the sensitive axis east of north


@dataclass(frozen=True)
class Gyro:
    """The gyro: output volts = bias_v + scale_v_per_deg_h x (sensed rate + rate errors)."""

    scale_v_per_deg_h: float = PAPER_SCALE_V_PER_DEG_H
    bias_v: float = 0.1
    arw_deg_rt_h: float = PAPER_ARW_DEG_RT_H
    bias_instability_deg_h: float = 0.0
    rrw_deg_h_rt_h: float = 0.0
    drift_deg_h_per_h: float = 0.0
    warmup_deg_h: float = 0.0
    warmup_tau_s: float = 0.0
    seed: int = 1


@dataclass(frozen=True)
class Turntable:
    """The turntable's errors and the real instrument's timing (the simulator's time map)."""

    index_error_arcsec: float = 0.0
    axis_tilt_arcsec: float = 0.0
    axis_tilt_dir_deg: float = 0.0
    ring_deg_h: float = 0.0
    ring_hz: float = 0.0
    ring_tau_s: float = 0.0
    index_s: float = 0.2
    settle_s: float = 2.5
    window_s: float = 0.5


@dataclass(frozen=True)
class Encoder:
    """The encoder's eccentricity: it reads theta + e [sin(theta - d) + sin d]."""

    eccentricity_arcsec: float = 0.0
    eccentricity_dir_deg: float = 0.0


@dataclass(frozen=True)
class Key:
    """One key of a scenario file: its type, range and unit."""

    kind: type  # float or int
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""

    def check(self, value: object) -> str | None:
        """Why ``value`` is not allowed (None when it is)."""
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            return f"must be a{'n integer' if self.kind is int else ' number'}, got {value!r}"
        if self.kind is int and not isinstance(value, numbers.Integral):
            return f"must be an integer, got {value!r}"
        if not math.isfinite(value):
            return f"must be finite, got {value!r}"
        if self.lo is not None and (value <= self.lo if self.lo_open else value < self.lo):
            return f"must be {'>' if self.lo_open else '>='} {self.lo:g}, got {value!r}"
        if self.hi is not None and (value >= self.hi if self.hi_open else value > self.hi):
            return f"must be {'<' if self.hi_open else '<='} {self.hi:g}, got {value!r}"
        return None

    def range_text(self) -> str:
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        return f"{'(' if self.lo_open or self.lo is None else '['}{lo}, {hi}" \
               f"{')' if self.hi_open or self.hi is None else ']'}"


_ANGLE = Key(float, 0.0, 360.0, hi_open=True, unit="deg")
_ARCSEC = Key(float, 0.0, 3600.0, unit="arcsec")

SECTIONS: dict[str, tuple[type, dict[str, Key]]] = {
    "site": (Site, {
        "latitude_deg": Key(float, -90.0, 90.0, lo_open=True, hi_open=True, unit="deg"),
        "heading_deg": Key(float, unit="deg"),  # any finite angle (the truth: mod 360)
    }),
    "gyro": (Gyro, {
        "scale_v_per_deg_h": Key(float, 0.0, 10.0, lo_open=True, unit="V/(deg/h)"),
        "bias_v": Key(float, -10.0, 10.0, unit="V"),
        "arw_deg_rt_h": Key(float, 0.0, 10.0, unit="deg/sqrt(h)"),
        "bias_instability_deg_h": Key(float, 0.0, 100.0, unit="deg/h"),
        "rrw_deg_h_rt_h": Key(float, 0.0, 100.0, unit="deg/h/sqrt(h)"),
        "drift_deg_h_per_h": Key(float, -1000.0, 1000.0, unit="deg/h per h"),
        "warmup_deg_h": Key(float, -1000.0, 1000.0, unit="deg/h"),
        "warmup_tau_s": Key(float, 0.0, 1.0e7, unit="s"),
        "seed": Key(int, 0, 2.0**64, hi_open=True),
    }),
    "turntable": (Turntable, {
        "index_error_arcsec": _ARCSEC,
        "axis_tilt_arcsec": _ARCSEC,
        "axis_tilt_dir_deg": _ANGLE,
        "ring_deg_h": Key(float, 0.0, 1000.0, unit="deg/h"),
        "ring_hz": Key(float, 0.0, 1000.0, unit="Hz"),
        "ring_tau_s": Key(float, 0.0, 1000.0, unit="s"),
        "index_s": Key(float, 0.0, 3600.0, unit="s"),
        "settle_s": Key(float, 0.0, 3600.0, unit="s"),
        "window_s": Key(float, 0.0, 3600.0, lo_open=True, unit="s"),
    }),
    "encoder": (Encoder, {
        "eccentricity_arcsec": _ARCSEC,
        "eccentricity_dir_deg": _ANGLE,
    }),
}
"""Every section and key of a scenario file with its dataclass, type, range and unit."""


@dataclass(frozen=True)
class Scenario:
    """A simulated world. ``name`` is the shipped name or the file's stem; ``file`` where
    it came from (None when made in Python)."""

    name: str = DEFAULT_SCENARIO
    description: str = ""
    file: Path | None = None
    site: Site = field(default_factory=Site)
    gyro: Gyro = field(default_factory=Gyro)
    turntable: Turntable = field(default_factory=Turntable)
    encoder: Encoder = field(default_factory=Encoder)
    # white noise of a window mean in mV when given directly (SimOptions.noise_mv), which
    # then replaces the one of gyro.arw_deg_rt_h
    noise_mv_override: float | None = None

    def __post_init__(self) -> None:
        where = str(self.file) if self.file is not None else f"scenario {self.name!r}"
        for section, (_cls, keys) in SECTIONS.items():
            part = getattr(self, section)
            for key, spec in keys.items():
                why = spec.check(getattr(part, key))
                if why:
                    raise InputError(f"{where}: [{section}] {key} {why}")
        if self.gyro.warmup_deg_h != 0.0 and not self.gyro.warmup_tau_s > 0.0:
            raise InputError(f"{where}: [gyro] warmup_tau_s must be > 0 when warmup_deg_h is "
                             f"not 0, got {self.gyro.warmup_tau_s!r}")
        if self.turntable.ring_deg_h != 0.0 and not self.turntable.ring_tau_s > 0.0:
            raise InputError(f"{where}: [turntable] ring_tau_s must be > 0 when ring_deg_h "
                             f"is not 0, got {self.turntable.ring_tau_s!r}")
        if self.noise_mv_override is not None and not self.noise_mv_override >= 0.0:
            raise InputError(f"{where}: noise_mv must be >= 0, got {self.noise_mv_override!r}")

    # ------------------------------------------------------------------ derived values
    @property
    def amplitude_v(self) -> float:
        """The Earth-rate curve's amplitude, scale x Omega cos(latitude), volts.

        Written as A45 cos(lat) / cos(45 deg), A45 = scale x Omega x cos(45 deg): the
        arithmetic of the historic plant (3.23 V cos(lat) / cos(45 deg)), so the paper
        scale gives its doubles at every latitude."""
        c45 = math.cos(45.0 * math.pi / 180.0)
        a45 = self.gyro.scale_v_per_deg_h * EARTH_RATE_DEG_H * c45
        return a45 * math.cos(self.site.latitude_deg * math.pi / 180.0) / c45

    @property
    def noise_mv(self) -> float:
        """White noise of one window mean, mV: ARW x 60 / sqrt(window_s) deg/h x scale
        (or the override)."""
        if self.noise_mv_override is not None:
            return self.noise_mv_override
        return (self.gyro.arw_deg_rt_h * 60.0 / math.sqrt(self.turntable.window_s)
                * self.gyro.scale_v_per_deg_h * 1e3)

    @property
    def tilt_heading_error_arcsec(self) -> float:
        """The LS heading's error that the axis tilt alone causes, arcsec (exact for the
        1-theta model: the phase of A cos(theta - psi) - C cos(theta - alpha))."""
        a = self.amplitude_v
        c = (self.gyro.scale_v_per_deg_h * EARTH_RATE_DEG_H
             * math.sin(math.radians(self.site.latitude_deg))
             * math.radians(self.turntable.axis_tilt_arcsec / 3600.0))
        psi = math.radians(self.site.heading_deg)
        alpha = math.radians(self.turntable.axis_tilt_dir_deg)
        got = math.atan2(a * math.sin(psi) - c * math.sin(alpha),
                         a * math.cos(psi) - c * math.cos(alpha))
        return math.degrees((got - psi + math.pi) % (2 * math.pi) - math.pi) * 3600.0

    def with_overrides(self, *, heading_deg: float | None = None,
                       latitude_deg: float | None = None, seed: int | None = None,
                       noise_mv: float | None = None,
                       window_s: float | None = None) -> Scenario:
        """This scenario with the values given (None: keep the scenario's), as they are (a
        heading of -10 stays -10, the plant's truth is 350: the historic arithmetic);
        window_s is the [turntable] one (the white noise of a window mean follows it, a
        noise_mv given stays the one of a window of that length)."""
        site = self.site
        if heading_deg is not None:
            site = replace(site, heading_deg=float(heading_deg))
        if latitude_deg is not None:
            site = replace(site, latitude_deg=float(latitude_deg))
        gyro = self.gyro if seed is None else replace(self.gyro, seed=int(seed))
        table = self.turntable if window_s is None else \
            replace(self.turntable, window_s=float(window_s))
        override = self.noise_mv_override if noise_mv is None else float(noise_mv)
        return replace(self, site=site, gyro=gyro, turntable=table, noise_mv_override=override)

    def plant_args(self, *, settle_clks: int, stop_quiet_clks: int) -> list[str]:
        """The plant options of every term but the historic ones (heading, latitude, seed,
        noise, bias, amplitude and the rate at rest, :meth:`seconds_per_clk`, which
        SimulatedInstrument passes) and the time map: the ``settle_clks`` clocks after a
        stop span settle_s, a move index_s; a move ends after ``stop_quiet_clks`` quiet
        clocks."""
        g, t, e = self.gyro, self.turntable, self.encoder
        opts: list[tuple[str, float | int]] = [
            ("settle-clks", settle_clks), ("index-s", t.index_s), ("settle-s", t.settle_s),
            ("stop-quiet-clks", stop_quiet_clks),
            ("scale-v-per-deg-h", g.scale_v_per_deg_h),
            ("bias-instability-deg-h", g.bias_instability_deg_h),
            ("flicker-tmin-s", FLICKER_TMIN_WINDOWS * t.window_s),
            ("flicker-tmax-s", FLICKER_TMAX_S),
            ("rrw-deg-h-rt-h", g.rrw_deg_h_rt_h), ("drift-deg-h-per-h", g.drift_deg_h_per_h),
            ("warmup-deg-h", g.warmup_deg_h), ("warmup-tau-s", g.warmup_tau_s),
            ("ring-deg-h", t.ring_deg_h), ("ring-hz", t.ring_hz), ("ring-tau-s", t.ring_tau_s),
            ("index-error-arcsec", t.index_error_arcsec),
            ("axis-tilt-arcsec", t.axis_tilt_arcsec),
            ("axis-tilt-dir-deg", t.axis_tilt_dir_deg),
            ("eccentricity-arcsec", e.eccentricity_arcsec),
            ("eccentricity-dir-deg", e.eccentricity_dir_deg),
        ]
        return [f"--{k}={v!r}" for k, v in opts]

    def seconds_per_clk(self, window_clks: int) -> float:
        """Instrument seconds per clock at rest: window_s per window's clocks."""
        return self.turntable.window_s / window_clks

    def as_dict(self) -> dict[str, Any]:
        """The scenario as the sections of its file (and name, description, file)."""
        out: dict[str, Any] = {"name": self.name, "description": self.description,
                               "file": None if self.file is None else str(self.file)}
        for section in SECTIONS:
            part = getattr(self, section)
            out[section] = {f.name: getattr(part, f.name) for f in fields(part)}
        return out


@dataclass(frozen=True)
class ScenarioInfo:
    """A shipped scenario: its name, description and file."""

    name: str
    description: str
    file: Path


# ------------------------------------------------------------------------ files

def scenarios_dir() -> Path:
    """The folder of the shipped scenarios."""
    return Path(str(resources.files("nsfpga.sim").joinpath("scenarios")))


def shipped_names() -> list[str]:
    """The names of the shipped scenarios, ``paper`` first."""
    names = sorted(p.stem for p in scenarios_dir().glob("*.toml"))
    return sorted(names, key=lambda n: n != DEFAULT_SCENARIO)


def _read_toml(path: Path) -> dict[str, Any]:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except OSError as exc:
        raise InputError(f"{path}: cannot read the scenario: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {' '.join(str(exc).split())}") from None


def _merge(doc: dict[str, Any], base: Scenario, path: Path, name: str) -> Scenario:
    """``doc`` (a parsed file) over ``base``: unknown sections or keys and wrong types are
    one-line errors; the values are range-checked when the Scenario is made."""
    description = doc.get("description", "")
    if not isinstance(description, str):
        raise InputError(f"{path}: description must be a string, got {description!r}")
    parts: dict[str, Any] = {}
    for section, table in doc.items():
        if section == "description":
            continue
        if section not in SECTIONS:
            raise InputError(f"{path}: unknown section or key {section!r} (known: "
                             f"description, {', '.join(f'[{s}]' for s in SECTIONS)})")
        if not isinstance(table, dict):
            raise InputError(f"{path}: [{section}] must be a table, got {table!r}")
        _cls, keys = SECTIONS[section]
        values = {}
        for key, value in table.items():
            if key not in keys:
                raise InputError(f"{path}: [{section}] unknown key {key!r} (known: "
                                 f"{', '.join(keys)})")
            why = keys[key].check(value)
            if why:
                raise InputError(f"{path}: [{section}] {key} {why}")
            values[key] = keys[key].kind(value)
        parts[section] = replace(getattr(base, section), **values)
    return replace(base, name=name, description=description, file=path, **parts)


def _load_file(path: Path, name: str) -> Scenario:
    doc = _read_toml(path)
    base = Scenario() if name == DEFAULT_SCENARIO and path == _shipped(DEFAULT_SCENARIO) \
        else paper()
    return _merge(doc, base, path, name)


def _shipped(name: str) -> Path:
    return scenarios_dir() / f"{name}.toml"


def paper() -> Scenario:
    """The shipped ``paper`` scenario (the base of every other)."""
    return _load_file(_shipped(DEFAULT_SCENARIO), DEFAULT_SCENARIO)


def load_scenario(spec: str | os.PathLike[str] | Scenario) -> Scenario:
    """A scenario by shipped name (``paper``, ``nav-fog``, ...), from a TOML file's path,
    or a :class:`Scenario` as it is. InputError (one line) for an unknown name or a bad
    file."""
    if isinstance(spec, Scenario):
        return spec
    text = os.fspath(spec)
    if not text.strip():
        raise InputError("the scenario must be a shipped name or a .toml file, got ''")
    looks_like_name = isinstance(spec, str) and os.sep not in text \
        and not text.endswith(".toml")
    if looks_like_name:
        path = _shipped(text)
        if path.is_file():
            return _load_file(path, text)
        if not Path(text).is_file():
            raise InputError(f"{text}: unknown scenario (shipped: "
                             f"{', '.join(shipped_names())}; or the path of a .toml file)")
    path = Path(text)
    if not path.is_file():
        raise InputError(f"{path}: no such scenario file")
    return _load_file(path, path.stem)


def list_scenarios() -> list[ScenarioInfo]:
    """The shipped scenarios (``paper`` first) with their descriptions."""
    out = []
    for name in shipped_names():
        s = load_scenario(name)
        out.append(ScenarioInfo(name=name, description=s.description, file=_shipped(name)))
    return out
