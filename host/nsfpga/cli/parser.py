# SPDX-License-Identifier: Apache-2.0
"""The parser of the ``nsfpga`` command line: its commands, options and help texts.

Defaults come from the API's option dataclasses (:mod:`nsfpga.options`), so the CLI and
the API cannot disagree on them.
"""

from __future__ import annotations

import argparse
import math

from nsfpga import __version__
from nsfpga.options import (
    DEFAULT_BAUD,
    DEFAULT_EPOCHS,
    DEFAULT_GOAL,
    DEFAULT_HIDDEN,
    DEFAULT_LR,
    DEFAULT_SAMPLE_RATE_HZ,
    MAX_HIDDEN,
    MAX_POSITIONS,
    MAX_RECORD_WINDOWS,
    MAX_WINDOW_S,
    MIN_POSITIONS,
    MIN_WINDOW_S,
    TRAINERS,
    SeekPlan,
)
from nsfpga.sim.scenario import DEFAULT_SCENARIO, paper

PROG = "nsfpga"
_PLAN = SeekPlan()
_PAPER = paper()

_DESCRIPTION = """\
nsfpga: host tool of the FPGA multi-position gyro north finder.

A gyro on an indexing turntable stops at n positions per revolution; the FPGA integrates
the gyro over a window at each stop and the host fits y = R + a cos(theta) + b sin(theta)
against the encoder angle theta. The heading psi = atan2(b, a) is the encoder angle at which
the gyro output peaks, reported in degrees [0, 360) and as deg/min/sec with its 1-sigma
uncertainty in arcsec (the Cramer-Rao bound sqrt(2/n) * sigma_w / A).

commands:
  fit    fit the heading from a records CSV file (a saved seek, or any CSV with the columns
         encoder [counts] and gyro_v [volts])
  seek   run a seek on the instrument over a serial port, or on the simulated instrument,
         save its records and report the heading
  load-weights
         validate a BP weights file (nsfpga fit/seek --weights-out) and load it into the
         instrument's network block (or the simulated instrument's)
  record a static recording: the turntable held, windows back to back for a duration,
         saved as CSV (on the instrument or the simulated one)
  allan  the Allan deviation of a static recording and its fitted noise terms (ARW, bias
         instability, rate random walk, drift)
  scenarios
         list the shipped scenarios of the simulated instrument (docs/scenarios.md)

Exit status: 0 success, 1 instrument/device error or a BP network that cannot be fitted
or quantised on the data (the LS result is still printed, with bp_error), 2 bad input or
usage, 130 interrupted.
Run 'nsfpga COMMAND --help' for the options of a command.
"""

_FIT_DESCRIPTION = """\
Fit the heading from a records CSV file by least squares with a bias term,
y = R + a cos(theta) + b sin(theta), on the actual encoder angles (any spacing, any n >= 4).

The file needs a header row with at least the columns 'encoder' (counts, 0..cpr-1) and
'gyro_v' (volts); 't_s' (seconds) is optional and other columns are ignored. Lines starting
with '#' are comments, '# key=value' ones metadata (a seek's records file carries cpr, the
simulated truth and its status there). The report gives the heading, its 1-sigma in arcsec,
the amplitude, bias, residual std and residual sum in volts, and the number of positions.
"""

_SEEK_DESCRIPTION = f"""\
Run one seek: configure the instrument for n positions, index the turntable through one
revolution, collect every position's window record, save the records as CSV while they
arrive, then fit the heading (least squares with a bias term) and report it next to the
heading the FPGA computed on chip and the host's float64 evaluation of the same formula.

With --port the seek runs on the instrument behind that serial port (a device such as
/dev/ttyUSB0, a pseudo-terminal, or socket://HOST:PORT). Without --port it runs on the
simulated instrument (the Verilated FPGA with a plant model), whose world is a scenario
(--scenario, default 'paper'; 'nsfpga scenarios' lists the shipped ones), whose --sim-*
options override that scenario's values when given, and whose true heading and scenario
are reported with the error.

Records go to --save DIR (default {{records_dir}})
as seek-YYYYmmdd-HHMMSS-<source>.csv.
Positions: {MIN_POSITIONS}..{MAX_POSITIONS}.
"""


_RECORD_DESCRIPTION = f"""\
Record the gyro with the turntable held: the FPGA integrates windows back to back (every
ADC sample in exactly one window) for --duration instrument seconds, at most
{MAX_RECORD_WINDOWS} windows; each window's record goes to the CSV as it arrives (a seek's
records format, '# mode=static' with window_s and scale_v_per_deg_h in its header, the
index column the window number, t_s its start in instrument seconds), ready for
'nsfpga allan'. Progress goes to stderr.

With --port the recording runs on the instrument behind that serial port; its window is
round(--window-s x --sample-rate-hz) samples. Without --port it runs on the simulated
instrument (--scenario and the --sim-* options as for 'nsfpga seek'), whose windows last
--window-s of its instrument time. A window is {MIN_WINDOW_S:g} .. {MAX_WINDOW_S:g} s, long
enough for the host to read each record over the link before the next ends; a window the
core still had to drop (the host too slow) is counted ('dropped') and makes the file
unusable for 'nsfpga allan'.
Records go to --save DIR (default {{records_dir}})
as record-YYYYmmdd-HHMMSS-<source>.csv.
Exit status: 0 every window recorded, 1 cut off or windows dropped (the file is kept),
2 bad input, 130 interrupted.
"""


_LOAD_DESCRIPTION = """\
Validate a BP weights file and load it into the network block of the instrument.

The whole file is checked first (format and version, the fixed-point formats it was
quantised for, the number of neurons, every value an integer in its range); then the
core's formats are read from the device and compared; only then are the weights written
(Device.load_weights). A refused file writes nothing. Without --port the weights are
loaded into the simulated instrument, as a check.
Exit status: 0 loaded, 2 bad file, 1 device failure.
"""


_SCENARIOS_DESCRIPTION = """\
List the scenarios shipped with nsfpga: the simulated instrument's worlds (site, gyro,
turntable, encoder), each a TOML file that '--scenario NAME' selects. Write your own from
one of them ('--scenario FILE.toml'); docs/scenarios.md has every key, its unit and range,
the models and their signs.
"""


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """Keeps the descriptions' line breaks."""


def _finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


_BP_EPILOG = """\
BP network (--method bp|all): a 1:N:1 network (tanh hidden layer, linear output) is trained
on x = theta/pi - 1 against the normalised gyro output; its heading is the phase of the
fitted curve's fundamental (same convention as LS: the angle where the curve peaks).
Trainers: 'lm' Levenberg-Marquardt (default; stops at --epochs or on convergence) and
'delta' the paper's online delta rule (learning rate --lr, stops when the epoch's summed
squared error falls below --goal or at --epochs). The network is quantised for the FPGA's
bp_infer block; the report gives its float64 heading and the on-chip computation run on
the bit-exact model. 'heading_deg' stays the least-squares heading (of --model) for every
method.
"""


def _add_bp_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("heading methods and the BP network")
    g.add_argument("--method", choices=("ls", "bp", "all"), default="ls",
                   help="ls: least-squares sinusoid only (default, the report as before); bp or "
                   "all: also train the BP network and report its heading beside the LS one "
                   "(bp puts the BP heading first in the text report)")
    g.add_argument("--hidden", type=int, default=DEFAULT_HIDDEN, metavar="N",
                   help=f"hidden neurons of the 1:N:1 network, 1..{MAX_HIDDEN} (the "
                   "core holds up to its BP_NMAX; default: %(default)s)")
    g.add_argument("--epochs", type=int, default=DEFAULT_EPOCHS, metavar="E",
                   help="training epochs, >= 1 (default: %(default)s, the paper's)")
    g.add_argument("--trainer", choices=TRAINERS, default="lm",
                   help="lm: Levenberg-Marquardt; delta: the paper's delta rule "
                   "(default: %(default)s)")
    g.add_argument("--lr", type=_finite_float, default=DEFAULT_LR, metavar="ALPHA",
                   help="delta rule learning rate, > 0 (default: %(default)s; the paper's value "
                   "is not in our source)")
    g.add_argument("--goal", type=_finite_float, default=DEFAULT_GOAL, metavar="D",
                   help="stop when the epoch's sum of squared normalised errors is below D, "
                   ">= 0 (default: %(default)s = run to --epochs or convergence)")
    g.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the initial weights, >= 0 (training is deterministic for a "
                   "seed; default: %(default)s)")
    g.add_argument("--plot", default=None, metavar="FILE.png",
                   help="draw the data, the fitted curve(s) and the residual series (the "
                   "paper's figures 5-7) to this image file")
    g.add_argument("--weights-out", default=None, metavar="FILE.json",
                   help="write the quantised BP network as a weights file for "
                   "'nsfpga load-weights' (needs --method bp or all)")


_MODEL_EPILOG = """\
least-squares models (--model; docs/estimators.md):
  ls        y = R + a cos(theta) + b sin(theta), the heading as before (default)
  drift     plus a polynomial in instrument time, degree --drift-degree (default: the
            --criterion's choice among 1..2, plus one, at most 2: the next term may hide in
            the curve); each record's window time is the plan's (index + settle + window per
            position, from the records' metadata or the scenario)
  harmonic  plus cos/sin of k theta, k = 2..--harmonics (turntable and mounting errors)
  gls       generalised least squares: the window means' covariance from a gyro description
            (--gyro-model: white noise, bias instability, rate random walk at the windows'
            exact times), plus a drift polynomial (--drift-degree; default from the
            description: 0, 1 with a drift, 2 with a warm-up); its sigma is the covariance's
            alone
  auto      the candidate with the lowest --criterion: without a gyro description ls, drift
            and harmonic; with one gls with a drift (from the description's degree up to 2)
            or harmonics: the description gives the noise, the criterion the terms; the
            report's model_choice says why
Each reports model, model_terms, heading_deg, sigma_arcsec and residual_std_v; ls, drift and
harmonic take sigma from the residuals, s^2 (X^T X)^-1.
"""


def _add_model_options(p: argparse.ArgumentParser) -> None:
    from nsfpga.estimation.models import CRITERIA, DEFAULT_HARMONICS, MAX_HARMONICS, MODELS

    g = p.add_argument_group("the least-squares model of the heading")
    g.add_argument("--model", default="ls", metavar="|".join(MODELS),
                   help="ls (default, the heading as before), drift, harmonic, gls or auto "
                   "(see 'least-squares models' below)")
    g.add_argument("--drift-degree", type=int, default=None, metavar="D",
                   help="degree of the drift polynomial in time (drift: >= 1, gls: >= 0; "
                   "default: chosen by --criterion)")
    g.add_argument("--harmonics", type=int, default=DEFAULT_HARMONICS, metavar="K",
                   help=f"harmonic: cos/sin of 2..K theta, K in 2..{MAX_HARMONICS} "
                   "(auto tries 2..K; default: %(default)s)")
    g.add_argument("--gyro-model", default=None, metavar="SCENARIO|ALLAN.json",
                   help="gls/auto: the gyro's noise, a scenario (name or .toml: its [gyro]) or "
                   "the JSON of 'nsfpga allan' (default: the simulated instrument's scenario, "
                   "or the one the records name)")
    g.add_argument("--criterion", default="bic", metavar="|".join(CRITERIA),
                   help="information criterion of auto and of a chosen drift degree "
                   "(default: %(default)s)")


def _records_dir_text() -> str:
    try:
        from nsfpga.io.records import default_records_dir

        return str(default_records_dir())
    except Exception:  # noqa: BLE001 - only for the help text
        return "<user data dir>/nsfpga/records"


def build_parser() -> argparse.ArgumentParser:
    """The argparse parser of ``nsfpga`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog=PROG, description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    fit = sub.add_parser(
        "fit",
        help="fit the heading from a records CSV file",
        description=_FIT_DESCRIPTION,
        formatter_class=_Formatter,
    )
    fit.add_argument("file", metavar="FILE.csv", help="records CSV file to fit")
    fit.add_argument(
        "--json", action="store_true", help="print the result as one JSON object instead of text"
    )
    fit.add_argument(
        "--cpr",
        type=int,
        default=None,
        metavar="N",
        help="encoder counts per revolution (theta = 2 pi * encoder / N); default: the "
        "file's '# cpr=' metadata, else 460800",
    )
    from nsfpga.estimation.engines import DEFAULT_ENGINE, ENGINE_HELP, ENGINES

    fit.add_argument(
        "--engine",
        choices=ENGINES,
        default=DEFAULT_ENGINE,
        help="who evaluates the on-chip heading formula on the file's windows: float64, the "
        "bit-exact model of the FPGA datapath, or the Verilated RTL (default: %(default)s; "
        "see 'engines' below)",
    )
    _add_bp_options(fit)
    _add_model_options(fit)
    fit.epilog = ENGINE_HELP + "\n" + _BP_EPILOG + "\n" + _MODEL_EPILOG
    fit.set_defaults(command="fit")

    seek = sub.add_parser(
        "seek",
        help="run a seek on the instrument (or the simulated one) and report the heading",
        description=_SEEK_DESCRIPTION.format(records_dir=_records_dir_text()),
        formatter_class=_Formatter,
    )
    seek.add_argument(
        "--port",
        default=None,
        help="serial port of the instrument: a device (/dev/ttyUSB0), a pty, or "
        "socket://HOST:PORT; without it the seek runs on the simulated instrument",
    )
    seek.add_argument(
        "--baud",
        type=int,
        default=DEFAULT_BAUD,
        metavar="B",
        help="serial line rate, bit/s, 8N1 (default: %(default)s)",
    )
    seek.add_argument(
        "--positions",
        type=int,
        default=_PLAN.positions,
        metavar="N",
        help=f"number of positions per revolution, {MIN_POSITIONS}..{MAX_POSITIONS} "
        "(step = 360/N deg; default: %(default)s)",
    )
    seek.add_argument(
        "--json", action="store_true", help="print the result as one JSON object instead of text"
    )
    seek.add_argument(
        "--save",
        default=None,
        metavar="DIR",
        help="folder for the records CSV (created if needed); default: the user data folder "
        "shown above",
    )
    _add_scenario_option(seek)
    seek.add_argument(
        "--sim-heading",
        type=_finite_float,
        default=None,
        metavar="DEG",
        help="simulated instrument: true heading, degrees (default: the scenario's; paper: "
        f"{_PAPER.site.heading_deg}, the paper's seeks, 194 deg 55')",
    )
    seek.add_argument(
        "--sim-latitude",
        type=_finite_float,
        default=None,
        metavar="DEG",
        help="simulated instrument: latitude, degrees in (-90, 90); sets the north Earth "
        f"rate Omega cos(latitude) (default: the scenario's; paper: {_PAPER.site.latitude_deg})",
    )
    seek.add_argument(
        "--sim-seed",
        type=int,
        default=None,
        metavar="N",
        help="simulated instrument: random seed of the gyro noise and every other random "
        f"term, >= 0 (default: the scenario's; paper: {_PAPER.gyro.seed})",
    )
    seek.add_argument(
        "--sim-noise-mv",
        type=_finite_float,
        default=None,
        metavar="MV",
        help="simulated instrument: white gyro noise of each position's window mean, mV, 1 "
        "sigma, >= 0; replaces the scenario's angle random walk (default: the scenario's; "
        f"paper: {_PAPER.noise_mv:g})",
    )
    seek.add_argument(
        "--sim-adc",
        choices=("spi", "sd"),
        default="spi",
        help="simulated instrument: gyro ADC front end built into the core, 'spi' (24-bit SPI "
        "ADC) or 'sd' (sigma-delta modulator + CIC decimator) (default: %(default)s)",
    )
    seek.add_argument(
        "--quiet", action="store_true", help="no progress lines on stderr (only the report)"
    )
    seek.add_argument(
        "--timing",
        choices=("instrument", "sim"),
        default=None,
        help="timing written to the core: 'instrument' = the real instrument's seconds below, "
        "converted with the core's clock; 'sim' = the simulated instrument's compressed "
        "timing (default: 'sim' without --port, 'instrument' with it)",
    )
    seek.add_argument(
        "--settle-s",
        type=_finite_float,
        default=_PLAN.settle_s,
        metavar="S",
        help="instrument timing: gyro settling time after the turntable stops, seconds "
        "(default: %(default)s, the paper's)",
    )
    seek.add_argument(
        "--window-samples",
        type=int,
        default=_PLAN.window_samples,
        metavar="N",
        help="instrument timing: ADC samples integrated per position (default: %(default)s, "
        "0.5 s at 1 kSPS)",
    )
    seek.add_argument(
        "--step-half-us",
        type=_finite_float,
        default=_PLAN.step_half_us,
        metavar="US",
        help="instrument timing: stepper pulse high and low time, microseconds "
        "(default: %(default)s)",
    )
    seek.add_argument(
        "--index-timeout-s",
        type=_finite_float,
        default=_PLAN.index_timeout_s,
        metavar="S",
        help="instrument timing: time allowed to reach each position, seconds "
        "(default: %(default)s)",
    )
    _add_bp_options(seek)
    _add_model_options(seek)
    seek.epilog = _BP_EPILOG + "\n" + _MODEL_EPILOG
    seek.set_defaults(command="seek")

    _add_record(sub)

    lw = sub.add_parser(
        "load-weights",
        help="validate a BP weights file and load it into the instrument",
        description=_LOAD_DESCRIPTION,
        formatter_class=_Formatter,
    )
    lw.add_argument("file", metavar="FILE.json", help="weights file written by --weights-out")
    lw.add_argument("--port", default=None,
                    help="serial port of the instrument (as for 'seek'); without it the "
                    "weights go into the simulated instrument")
    lw.add_argument("--baud", type=int, default=DEFAULT_BAUD, metavar="B",
                    help="serial line rate, bit/s, 8N1 (default: %(default)s)")
    lw.add_argument("--json", action="store_true",
                    help="print the result as one JSON object instead of text")
    _add_scenario_option(lw)
    lw.set_defaults(command="load-weights")

    from nsfpga.cli.characterise import add_allan

    add_allan(sub, _Formatter)
    sc = sub.add_parser(
        "scenarios",
        help="list the shipped scenarios of the simulated instrument",
        description=_SCENARIOS_DESCRIPTION,
        formatter_class=_Formatter,
    )
    sc.add_argument("--json", action="store_true",
                    help="print a JSON list of {name, description, file} instead of text")
    sc.set_defaults(command="scenarios")
    return parser


def _add_record(sub: argparse._SubParsersAction) -> None:
    rec = sub.add_parser(
        "record",
        help="record the gyro with the turntable held, windows back to back (a static "
        "recording for 'nsfpga allan')",
        description=_RECORD_DESCRIPTION.format(records_dir=_records_dir_text()),
        formatter_class=_Formatter,
    )
    rec.add_argument("--duration", type=_finite_float, required=True, metavar="S",
                     help="instrument seconds to record, > 0 (rounded up to whole windows)")
    rec.add_argument("--window-s", type=_finite_float, default=None, metavar="W",
                     help=f"window length, seconds, {MIN_WINDOW_S:g} .. {MAX_WINDOW_S:g} "
                     "(default: the scenario's window_s on the simulated instrument, "
                     f"paper {_PAPER.turntable.window_s:g}; 0.5 on a real one)")
    rec.add_argument("--port", default=None,
                     help="serial port of the instrument (as for 'seek'); without it the "
                     "recording runs on the simulated instrument")
    rec.add_argument("--baud", type=int, default=DEFAULT_BAUD, metavar="B",
                     help="serial line rate, bit/s, 8N1 (default: %(default)s)")
    rec.add_argument("--sample-rate-hz", type=_finite_float, default=DEFAULT_SAMPLE_RATE_HZ,
                     metavar="HZ",
                     help="real instrument: the gyro ADC's output rate, samples/s, which "
                     "turns --window-s into samples (default: %(default)g)")
    rec.add_argument("--scale-v-per-deg-h", type=_finite_float, default=None, metavar="S",
                     help="gyro scale factor, V per deg/h, written to the file for 'nsfpga "
                     "allan' (default: the scenario's on the simulated instrument, none on "
                     "a real one)")
    rec.add_argument("--json", action="store_true",
                     help="print the result as one JSON object instead of text")
    rec.add_argument("--save", default=None, metavar="DIR",
                     help="folder for the records CSV (created if needed); default: the user "
                     "data folder shown above")
    rec.add_argument("--quiet", action="store_true",
                     help="no progress lines on stderr (only the result)")
    _add_scenario_option(rec)
    _add_sim_overrides(rec)
    rec.set_defaults(command="record")


def _add_sim_overrides(p: argparse.ArgumentParser) -> None:
    """The --sim-* options of a static recording (as seek's, for the window's world)."""
    p.add_argument("--sim-heading", type=_finite_float, default=None, metavar="DEG",
                   help="simulated instrument: the heading of the held table, degrees "
                   "(default: the scenario's)")
    p.add_argument("--sim-latitude", type=_finite_float, default=None, metavar="DEG",
                   help="simulated instrument: latitude, degrees in (-90, 90) (default: the "
                   "scenario's)")
    p.add_argument("--sim-seed", type=int, default=None, metavar="N",
                   help="simulated instrument: random seed of every noise term, >= 0 "
                   "(default: the scenario's)")
    p.add_argument("--sim-noise-mv", type=_finite_float, default=None, metavar="MV",
                   help="simulated instrument: white gyro noise of one window mean, mV, 1 "
                   "sigma, >= 0; replaces the scenario's angle random walk (default: the "
                   "scenario's)")
    p.add_argument("--sim-adc", choices=("spi", "sd"), default="spi",
                   help="simulated instrument: gyro ADC front end, 'spi' or 'sd' (default: "
                   "%(default)s)")


def _add_scenario_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--scenario",
        default=None,
        metavar="FILE.toml|NAME",
        help="simulated instrument: its world, a shipped scenario's name ('nsfpga scenarios' "
        "lists them) or a TOML file (docs/scenarios.md has every key); keys a file leaves "
        f"out take the paper scenario's values (default: {DEFAULT_SCENARIO}, today's world)",
    )
