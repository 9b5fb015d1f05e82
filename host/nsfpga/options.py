# SPDX-License-Identifier: Apache-2.0
"""The options of the API as small typed dataclasses, each checked when it is made.

:class:`Connection` says where the instrument is, :class:`SimOptions` what the simulated
instrument simulates (a scenario and overrides of it), :class:`SeekPlan` what a seek does
(positions and timing), :class:`RecordPlan` what a static recording does,
:class:`BpOptions` how the BP network is trained and :class:`ModelOptions` which
least-squares model gives the heading (docs/estimators.md). A bad value raises
:class:`OptionError` (an :class:`~nsfpga.errors.InputError`) that names the field, so the
CLI can name its flag.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from nsfpga.errors import InputError

if TYPE_CHECKING:
    from nsfpga.estimation.gyro_covariance import GyroNoise
    from nsfpga.sim.instrument import SimProfile
    from nsfpga.sim.scenario import Scenario

DEFAULT_BAUD = 115_200
MIN_POSITIONS = 4
MAX_POSITIONS = 4096  # the core's position counter (PW = 12 bits)
MAX_WINDOW_SAMPLES = 2**20 - 1  # the core's window counter (NW = 20 bits)
MAX_RECORD_WINDOWS = 2**20  # windows of one static recording (the core's WINW = 20 bits)
MIN_WINDOW_S = 0.01  # a static recording's shortest window (a record's 950 bits at 115200 baud
                     # take 8.2 ms: a real instrument's link cannot carry shorter ones)
MAX_WINDOW_S = 3600.0  # and its longest (the scenario's [turntable] window_s range)
DEFAULT_SAMPLE_RATE_HZ = 1000.0  # a real instrument's ADC output rate (SeekPlan's 500 = 0.5 s)
METHODS = ("ls", "bp", "all")
TIMINGS = ("instrument", "sim")
SIM_ADCS = ("spi", "sd")

# The BP network's defaults (the paper's 1:5:1 network, 2000 epochs).
MAX_HIDDEN = 256
TRAINERS = ("lm", "delta")
DEFAULT_HIDDEN = 5
DEFAULT_EPOCHS = 2000
DEFAULT_LR = 0.05
DEFAULT_GOAL = 0.0


class OptionError(InputError):
    """A bad option value: ``field`` is the dataclass field, ``text`` what is wrong with it
    (the message is ``"<field> <text>"``)."""

    def __init__(self, field: str, text: str) -> None:
        super().__init__(f"{field} {text}")
        self.field = field
        self.text = text


def _number(field: str, value: object, need: str = "must be a finite number") -> float:
    """``value`` as a float; OptionError(field, need ...) unless a finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value):
        raise OptionError(field, f"{need}, got {value!r}")
    return float(value)


def _whole(field: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise OptionError(field, f"must be a whole number, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Connection:
    """Where the instrument is: a serial device (``/dev/ttyUSB0``), a pseudo-terminal or
    ``socket://HOST:PORT``; ``port=None`` starts the simulated instrument."""

    port: str | None = None
    baud: int = DEFAULT_BAUD

    def __post_init__(self) -> None:
        if _whole("baud", self.baud) <= 0:
            raise OptionError("baud", f"must be a positive bit rate, got {self.baud}")
        if self.port is not None and not str(self.port).strip():
            raise OptionError("port", "must name a device, a pty or socket://HOST:PORT")


@dataclass(frozen=True)
class SimOptions:
    """The simulated instrument: a scenario (docs/scenarios.md) and overrides of it.

    ``scenario`` is a shipped name (``paper``, ``nav-fog``, ...; ``nsfpga scenarios``
    lists them), the path of a TOML file, or a :class:`~nsfpga.sim.scenario.Scenario`.
    Every other field left None takes the scenario's value; one that is given overrides
    it: ``heading_deg`` and ``latitude_deg`` its [site], ``seed`` its [gyro] seed,
    ``noise_mv`` (the white noise of one window mean, mV, 1 sigma) its [gyro] ARW. The
    paper scenario's values are 194.9167, 45, 1 and 2.1, today's defaults, so
    ``SimOptions(heading_deg=87.3)`` is the simulated instrument it always was.
    """

    heading_deg: float | None = None
    latitude_deg: float | None = None
    seed: int | None = None
    noise_mv: float | None = None
    adc: str = "spi"  # the core's ADC front end: "spi" or "sd" (sigma-delta + CIC)
    scenario: str | os.PathLike[str] | Scenario = "paper"
    # The simulated window: ``window_s`` overrides the scenario's [turntable] window_s (the
    # instrument seconds of one window), ``window_samples`` the samples the simulator puts
    # in it (None: SimProfile's 16); the simulated ADC then runs at window_samples /
    # window_s samples per instrument second. A static recording wants longer windows in
    # clocks than a seek (RECORD_SIM_WINDOW_CLKS, nsfpga.api.record_sim_options).
    window_s: float | None = None
    window_samples: int | None = None

    def __post_init__(self) -> None:
        if self.heading_deg is not None:
            _number("heading_deg", self.heading_deg)
        if self.latitude_deg is not None and \
                not -90.0 < _number("latitude_deg", self.latitude_deg) < 90.0:
            raise OptionError("latitude_deg", "must be strictly between -90 and 90 degrees, "
                              f"got {self.latitude_deg}")
        if self.noise_mv is not None and _number("noise_mv", self.noise_mv) < 0.0:
            raise OptionError("noise_mv", f"must be >= 0, got {self.noise_mv}")
        if self.seed is not None and not 0 <= _whole("seed", self.seed) < 2**64:
            raise OptionError("seed", f"must be >= 0 (and < 2^64), got {self.seed}")
        if self.adc not in SIM_ADCS:
            raise OptionError("adc", f"must be one of {', '.join(SIM_ADCS)}, got {self.adc!r}")
        if self.window_s is not None and \
                not 0.0 < _number("window_s", self.window_s) <= MAX_WINDOW_S:
            raise OptionError("window_s", f"must be > 0 and <= {MAX_WINDOW_S:g} s, "
                              f"got {self.window_s}")
        if self.window_samples is not None and \
                not 1 <= _whole("window_samples", self.window_samples) <= MAX_WINDOW_SAMPLES:
            raise OptionError("window_samples", f"must be 1..{MAX_WINDOW_SAMPLES}, "
                              f"got {self.window_samples}")
        self.world()  # a bad scenario is an error here, naming the field

    def profile(self) -> SimProfile:
        """The simulator's compressed timing: SimProfile with this front end and, when
        given, this many samples per window."""
        from nsfpga.sim.instrument import SimProfile

        extra = {} if self.window_samples is None else {"window_samples": self.window_samples}
        return SimProfile(adc_frontend=self.adc, **extra)

    def world(self) -> Scenario:
        """The scenario with the overrides applied (what the simulator simulates)."""
        from nsfpga.sim.scenario import Scenario, load_scenario

        if not isinstance(self.scenario, str | os.PathLike | Scenario):
            raise OptionError("scenario", "must be a shipped name, a .toml path or a "
                              f"Scenario, got {self.scenario!r}")
        try:
            return load_scenario(self.scenario).with_overrides(
                heading_deg=self.heading_deg, latitude_deg=self.latitude_deg,
                seed=self.seed, noise_mv=self.noise_mv, window_s=self.window_s)
        except OptionError:
            raise
        except InputError as exc:
            raise OptionError("scenario", str(exc)) from None


@dataclass(frozen=True)
class SeekPlan:
    """What a seek does: n positions per revolution (step 360/n degrees) and its timing.

    timing: ``"instrument"`` writes the seconds below converted with the core's clock,
    ``"sim"`` the simulated instrument's compressed timing, ``None`` chooses ``"sim"`` on
    the simulated instrument and ``"instrument"`` on a real one.
    """

    positions: int = 90
    timing: str | None = None
    settle_s: float = 2.5  # gyro settling after the turntable stops (the paper's)
    window_samples: int = 500  # ADC samples integrated per position (0.5 s at 1 kSPS)
    step_half_us: float = 25.0  # stepper pulse high and low time
    index_timeout_s: float = 2.0  # time allowed to reach each position

    def __post_init__(self) -> None:
        if not MIN_POSITIONS <= _whole("positions", self.positions) <= MAX_POSITIONS:
            raise OptionError("positions", f"must be {MIN_POSITIONS}..{MAX_POSITIONS}, "
                              f"got {self.positions}")
        if self.timing is not None and self.timing not in TIMINGS:
            raise OptionError("timing", f"must be one of {', '.join(TIMINGS)}, "
                              f"got {self.timing!r}")
        if _number("settle_s", self.settle_s) < 0.0:
            raise OptionError("settle_s", f"must be >= 0, got {self.settle_s}")
        if _number("index_timeout_s", self.index_timeout_s) <= 0.0:
            raise OptionError("index_timeout_s", f"must be > 0, got {self.index_timeout_s}")
        if _number("step_half_us", self.step_half_us) <= 0.0:
            raise OptionError("step_half_us", f"must be > 0, got {self.step_half_us}")
        if not 1 <= _whole("window_samples", self.window_samples) <= MAX_WINDOW_SAMPLES:
            raise OptionError("window_samples", f"must be 1..{MAX_WINDOW_SAMPLES}, "
                              f"got {self.window_samples}")


@dataclass(frozen=True)
class RecordPlan:
    """What a static recording does: the turntable held, windows back to back for at least
    ``duration_s`` instrument seconds (ceil(duration_s / window) windows, at most
    2^20).

    window_s: the window length, MIN_WINDOW_S .. MAX_WINDOW_S (None: the simulated
    instrument's window, else 0.5 s); on a real instrument it becomes round(window_s x
    sample_rate_hz) samples (the ADC's output rate, which the core does not know), on the
    simulated one the samples its ADC makes in that time. scale_v_per_deg_h goes into the
    records file for ``nsfpga allan`` (None: the scenario's on the simulated instrument,
    none on a real one).
    """

    duration_s: float
    window_s: float | None = None
    sample_rate_hz: float = DEFAULT_SAMPLE_RATE_HZ
    scale_v_per_deg_h: float | None = None

    def __post_init__(self) -> None:
        if not _number("duration_s", self.duration_s) > 0.0:
            raise OptionError("duration_s", f"must be > 0 s, got {self.duration_s}")
        if self.window_s is not None and \
                not MIN_WINDOW_S <= _number("window_s", self.window_s) <= MAX_WINDOW_S:
            raise OptionError("window_s", f"must be {MIN_WINDOW_S:g} .. {MAX_WINDOW_S:g} s, "
                              f"got {self.window_s}")
        if not _number("sample_rate_hz", self.sample_rate_hz) > 0.0:
            raise OptionError("sample_rate_hz", f"must be > 0, got {self.sample_rate_hz}")
        if self.scale_v_per_deg_h is not None and \
                not _number("scale_v_per_deg_h", self.scale_v_per_deg_h) > 0.0:
            raise OptionError("scale_v_per_deg_h", f"must be > 0 V per deg/h, "
                              f"got {self.scale_v_per_deg_h}")
        if self.window_s is not None:
            self.windows(self.window_s)

    def windows(self, window_s: float) -> int:
        """The windows that cover duration_s with windows of ``window_s`` (OptionError on
        duration_s when more than the core records, 2^20)."""
        n = max(1, math.ceil(self.duration_s / window_s - 1e-9))
        if n > MAX_RECORD_WINDOWS:
            raise OptionError("duration_s", f"needs {n} windows of {window_s:g} s; a "
                              f"recording holds at most {MAX_RECORD_WINDOWS} (2^20): "
                              f"at most {MAX_RECORD_WINDOWS * window_s:g} s, or longer "
                              "windows")
        return n


@dataclass(frozen=True)
class BpOptions:
    """Training of the paper's 1:N:1 BP network (tanh hidden layer, linear output).

    trainer ``"lm"`` (Levenberg-Marquardt, stops at ``epochs`` or on convergence) or
    ``"delta"`` (the paper's delta rule with learning rate ``lr``, stops when an epoch's
    summed squared normalised error is below ``goal``); ``seed`` seeds the initial weights.
    """

    hidden: int = DEFAULT_HIDDEN
    epochs: int = DEFAULT_EPOCHS
    trainer: str = "lm"
    lr: float = DEFAULT_LR
    goal: float = DEFAULT_GOAL
    seed: int = 0

    def __post_init__(self) -> None:
        if not 1 <= _whole("hidden", self.hidden) <= MAX_HIDDEN:
            raise OptionError("hidden", f"must be 1 .. {MAX_HIDDEN} (neurons of the hidden "
                              f"layer), got {self.hidden}")
        if _whole("epochs", self.epochs) < 1:
            raise OptionError("epochs", f"must be a whole number >= 1, got {self.epochs}")
        if self.trainer not in TRAINERS:
            raise OptionError("trainer", f"must be one of {', '.join(TRAINERS)}, "
                              f"got {self.trainer!r}")
        lr_need = "(the learning rate) must be a finite number > 0"
        if not _number("lr", self.lr, lr_need) > 0.0:
            raise OptionError("lr", f"{lr_need}, got {self.lr}")
        if not _number("goal", self.goal) >= 0.0:
            raise OptionError("goal", f"must be a finite number >= 0, got {self.goal}")
        if _whole("seed", self.seed) < 0:
            raise OptionError("seed", f"must be >= 0, got {self.seed}")


def check_method(method: str) -> str:
    """The heading method: ``ls`` (least squares), ``bp`` or ``all`` (LS and BP)."""
    if method not in METHODS:
        raise OptionError("method", f"must be one of {', '.join(METHODS)}, got {method!r}")
    return method


@dataclass(frozen=True)
class ModelOptions:
    """The least-squares model of the heading (docs/estimators.md).

    model: ``ls`` (bias, cos, sin: the heading as before), ``drift`` (plus a polynomial in
    instrument time), ``harmonic`` (plus cos/sin of 2..K theta), ``gls`` (generalised
    least squares with the window means' covariance from a gyro description, plus a drift
    polynomial of degree >= 0) or ``auto`` (the candidate with the lowest ``criterion``).
    drift_degree: the polynomial's degree (None: chosen by the criterion, at most 2;
    docs/estimators.md). harmonics: K, >= 2. gyro_model: the gyro description for gls and auto
    (a scenario's name or TOML file, the JSON of ``nsfpga allan`` or a mapping of its keys,
    a Scenario or a GyroNoise; None: the simulated instrument's scenario where known).
    criterion: ``bic`` or ``aic``.
    """

    model: str = "ls"
    drift_degree: int | None = None
    harmonics: int = 3
    gyro_model: str | os.PathLike[str] | Scenario | Mapping[str, Any] | GyroNoise | None = None
    criterion: str = "bic"

    def __post_init__(self) -> None:
        from nsfpga.estimation import models

        if self.model not in models.MODELS:
            raise OptionError("model", f"must be one of {', '.join(models.MODELS)}, "
                              f"got {self.model!r}")
        if self.drift_degree is not None:
            low = 1 if self.model == "drift" else 0
            if not low <= _whole("drift_degree", self.drift_degree) <= models.MAX_DRIFT_DEGREE:
                raise OptionError("drift_degree", f"must be {low}..{models.MAX_DRIFT_DEGREE}"
                                  f"{' for model drift' if low else ''}, "
                                  f"got {self.drift_degree}")
        if not 2 <= _whole("harmonics", self.harmonics) <= models.MAX_HARMONICS:
            raise OptionError("harmonics", f"must be 2..{models.MAX_HARMONICS} (the highest "
                              f"multiple of theta), got {self.harmonics}")
        if self.criterion not in models.CRITERIA:
            raise OptionError("criterion", f"must be one of {', '.join(models.CRITERIA)}, "
                              f"got {self.criterion!r}")
        self.noise()  # a bad description is an error here, naming the field

    def noise(self) -> GyroNoise | None:
        """The gyro description as a GyroNoise (None when none was given)."""
        if self.gyro_model is None:
            return None
        from nsfpga.estimation.gyro_covariance import load_gyro_noise

        try:
            return load_gyro_noise(self.gyro_model)
        except InputError as exc:
            raise OptionError("gyro_model", str(exc)) from None
