# SPDX-License-Identifier: Apache-2.0
"""The ``nsfpga`` command line: ``nsfpga fit`` (fit a records CSV), ``nsfpga seek``,
``nsfpga record``, ``nsfpga allan``, ``nsfpga load-weights`` and ``nsfpga scenarios``, each a
thin layer over :mod:`nsfpga.api`.

The parsed options become the API's dataclasses here (:func:`seek_options`,
:func:`bp_options`), with a bad value reported under its flag's name. Every nsfpga error is
printed as one line ``nsfpga: error: <message>`` on stderr with its exit code (2 bad input,
1 device); usage errors exit 2, Ctrl-C exits 130.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from nsfpga.cli.characterise import cmd_allan
from nsfpga.cli.parser import PROG, build_parser
from nsfpga.errors import InputError, NsfpgaError
from nsfpga.options import (
    BpOptions,
    Connection,
    ModelOptions,
    OptionError,
    RecordPlan,
    SeekPlan,
    SimOptions,
)
from nsfpga.sim.scenario import DEFAULT_SCENARIO

T = TypeVar("T")

_CONNECTION_FLAGS = {"port": "--port", "baud": "--baud"}
_SIM_FLAGS = {"heading_deg": "--sim-heading", "latitude_deg": "--sim-latitude",
              "seed": "--sim-seed", "noise_mv": "--sim-noise-mv", "adc": "--sim-adc",
              "scenario": "--scenario"}
_PLAN_FLAGS = {"positions": "--positions", "timing": "--timing", "settle_s": "--settle-s",
               "window_samples": "--window-samples", "step_half_us": "--step-half-us",
               "index_timeout_s": "--index-timeout-s"}
_RECORD_FLAGS = {"duration_s": "--duration", "window_s": "--window-s",
                 "sample_rate_hz": "--sample-rate-hz",
                 "scale_v_per_deg_h": "--scale-v-per-deg-h", **_SIM_FLAGS}
_BP_FLAGS = {"hidden": "--hidden", "epochs": "--epochs", "trainer": "--trainer", "lr": "--lr",
             "goal": "--goal", "seed": "--seed", "method": "--method",
             "weights_out": "--weights-out"}
_MODEL_FLAGS = {"model": "--model", "drift_degree": "--drift-degree",
                "harmonics": "--harmonics", "gyro_model": "--gyro-model",
                "criterion": "--criterion", "positions": "--positions"}


def _flagged(flags: Mapping[str, str], make: Callable[[], T]) -> T:
    """``make()``, with an OptionError reported under the CLI flag of its field."""
    try:
        return make()
    except OptionError as exc:
        raise InputError(f"{flags.get(exc.field, exc.field)} {exc.text}") from None


@dataclass(frozen=True)
class SeekCommand:
    """``nsfpga seek``'s options as the API takes them."""

    connection: Connection
    sim: SimOptions
    plan: SeekPlan
    method: str
    bp: BpOptions
    model: ModelOptions = ModelOptions()


def connection(args: argparse.Namespace) -> Connection:
    return _flagged(_CONNECTION_FLAGS, lambda: Connection(port=args.port, baud=args.baud))


def bp_options(args: argparse.Namespace) -> BpOptions:
    return _flagged(_BP_FLAGS, lambda: BpOptions(
        hidden=args.hidden, epochs=args.epochs, trainer=args.trainer, lr=args.lr,
        goal=args.goal, seed=args.seed))


def model_options(args: argparse.Namespace) -> ModelOptions:
    return _flagged(_MODEL_FLAGS, lambda: ModelOptions(
        model=args.model, drift_degree=args.drift_degree, harmonics=args.harmonics,
        gyro_model=args.gyro_model, criterion=args.criterion))


def _check_bp_outputs(args: argparse.Namespace) -> None:
    from nsfpga.estimation.bp_fit import check_outputs

    _flagged(_BP_FLAGS, lambda: check_outputs(args.method, args.weights_out))


def sim_options(args: argparse.Namespace) -> SimOptions:
    """The simulated instrument's options: the scenario (--scenario, default paper) and the
    --sim-* flags that were given on the command line (their defaults are None, so a flag
    not given leaves the scenario's value)."""
    return _flagged(_SIM_FLAGS, lambda: SimOptions(
        heading_deg=getattr(args, "sim_heading", None),
        latitude_deg=getattr(args, "sim_latitude", None),
        seed=getattr(args, "sim_seed", None), noise_mv=getattr(args, "sim_noise_mv", None),
        adc=getattr(args, "sim_adc", "spi"),
        scenario=args.scenario if args.scenario is not None else DEFAULT_SCENARIO))


def seek_options(args: argparse.Namespace) -> SeekCommand:
    """The seek's dataclasses from the parsed options (InputError naming the flag)."""
    conn = connection(args)
    sim = sim_options(args)
    plan = _flagged(_PLAN_FLAGS, lambda: SeekPlan(
        positions=args.positions, timing=args.timing, settle_s=args.settle_s,
        window_samples=args.window_samples, step_half_us=args.step_half_us,
        index_timeout_s=args.index_timeout_s))
    opts = bp_options(args)
    _check_bp_outputs(args)
    model = model_options(args)
    from nsfpga.estimation.models import min_positions

    need = min_positions(model.model, model.drift_degree, model.harmonics)
    if plan.positions < need:
        raise InputError(f"--positions {plan.positions} are too few for --model "
                         f"{model.model} (at least {need})")
    if conn.port and model.model == "gls" and model.gyro_model is None:
        raise InputError("--gyro-model is needed for model gls on a real instrument: a "
                         "scenario (name or .toml) or the JSON of nsfpga allan")
    return SeekCommand(connection=conn, sim=sim, plan=plan, method=args.method, bp=opts,
                       model=model)


def _say(msg: str) -> None:
    print(f"{PROG}: {msg}", file=sys.stderr, flush=True)


def _say_bp_error(report: Mapping[str, Any]) -> bool:
    """After the report is printed: one error line on stderr if the BP fit failed (True)."""
    if not report.get("bp_error"):
        return False
    print(f"{PROG}: error: BP fit failed ({report['bp_error']}); the LS result stands",
          file=sys.stderr)
    return True


def _cmd_fit(args: argparse.Namespace) -> int:
    from nsfpga import api
    from nsfpga.estimation.engines import engine_text
    from nsfpga.io.report import json_report, text_report

    opts = bp_options(args)
    _check_bp_outputs(args)
    model = model_options(args)
    records = api.load_records(args.file, cpr=args.cpr)
    res = _flagged(_MODEL_FLAGS, lambda: api.fit_records(
        records, method=args.method, engine=args.engine, bp_options=opts, plot=args.plot,
        weights_out=args.weights_out, progress=_say, model=model))
    out = json_report(res.report) + "\n" if args.json else \
        text_report(res.report) + engine_text(res.report)
    sys.stdout.write(out)
    sys.stdout.flush()
    return 1 if _say_bp_error(res.report) else 0


def _cmd_seek(args: argparse.Namespace) -> int:
    from nsfpga import api
    from nsfpga.io.report import json_report, text_report

    cmd = seek_options(args)

    def progress(msg: str) -> None:
        if not args.quiet:
            print(msg, file=sys.stderr, flush=True)

    try:
        with api.Instrument.connect(cmd.connection, sim=cmd.sim, progress=progress) as inst:
            result = _flagged(_MODEL_FLAGS, lambda: inst.seek(
                cmd.plan, method=cmd.method, bp_options=cmd.bp, save=args.save,
                plot=args.plot, weights_out=args.weights_out, model=cmd.model))
    except api.SeekInterrupted as stop:
        print(f"{PROG}: interrupted; {stop.records_kept} records kept in {stop.records_file}",
              file=sys.stderr)
        return 130
    if not result.complete:
        print(f"{PROG}: error: seek cut off after {len(result.records)} of "
              f"{result.positions} positions ({result.reason}); records kept in "
              f"{result.records_file}", file=sys.stderr)
    if result.report is None:
        if result.complete:
            print(f"{PROG}: error: {len(result.records)} positions are too few to fit "
                  "(at least 4)", file=sys.stderr)
        return 1
    print(json_report(result.report) if args.json else text_report(result.report))
    if _say_bp_error(result.report):
        return 1
    return 0 if result.complete else 1


def _cmd_record(args: argparse.Namespace) -> int:
    from nsfpga import api

    conn = connection(args)
    plan = _flagged(_RECORD_FLAGS, lambda: RecordPlan(
        duration_s=args.duration, window_s=args.window_s, sample_rate_hz=args.sample_rate_hz,
        scale_v_per_deg_h=args.scale_v_per_deg_h))
    sim = None
    if not conn.port:
        base = sim_options(args)
        sim = _flagged(_RECORD_FLAGS, lambda: api.record_sim_options(
            args.window_s, heading_deg=base.heading_deg, latitude_deg=base.latitude_deg,
            seed=base.seed, noise_mv=base.noise_mv, adc=base.adc, scenario=base.scenario))

    def progress(msg: str) -> None:
        if not args.quiet:
            print(msg, file=sys.stderr, flush=True)

    try:
        with api.Instrument.connect(conn, sim=sim, progress=progress) as inst:
            res = _flagged(_RECORD_FLAGS, lambda: inst.record(plan, save=args.save))
    except api.RecordInterrupted as stop:
        print(f"{PROG}: interrupted; {stop.records_kept} windows kept in {stop.records_file}",
              file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps(res.report, indent=2))
    else:
        r = res.report
        print(f"records file    {r['records_file']}\n"
              f"windows         {r['windows']} of {r['window_s']:g} s "
              f"({r['window_samples']} samples): {r['duration_s']:g} s"
              + (f", scenario {r['scenario']}" if r.get("scenario") else "") + "\n"
              f"dropped         {r['dropped']}\n"
              f"wall time       {r['wall_s']:.1f} s ({r['windows_per_s'] or 0:.0f} windows/s)")
    if not res.complete:
        print(f"{PROG}: error: recording cut off after {res.windows} of "
              f"{res.windows_planned} windows ({res.reason}); records kept in "
              f"{res.records_file}", file=sys.stderr)
        return 1
    if res.dropped:
        print(f"{PROG}: error: {res.dropped} of {res.windows_planned} windows were dropped "
              "(the host did not read the records as fast as the windows came): the file is "
              "not back to back", file=sys.stderr)
        return 1
    return 0


def _cmd_load_weights(args: argparse.Namespace) -> int:
    from nsfpga import api

    conn = connection(args)
    sim = sim_options(args)
    weights = api.read_weights(args.file)
    with api.Instrument.connect(conn, sim=sim, progress=_say) as inst:
        try:
            q = inst.load_network(weights)
        except InputError as exc:
            raise InputError(f"{args.file}: {exc}") from None
    out = {"weights_file": str(args.file), "target": "serial" if args.port else "sim",
           "port": args.port, "hidden": q.hidden, "sh1": q.sh1, "sh2": q.sh2, "b2": q.b2,
           "ram_words": len(q.ram_words()), "loaded": True,
           "trained_heading_deg": weights.doc.get("training", {}).get("heading_deg")}
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        where = args.port or "the simulated instrument"
        print(f"loaded {args.file} into {where}: 1:{q.hidden}:1 network, "
              f"{out['ram_words']} RAM words, sh1 {q.sh1}, sh2 {q.sh2}, b2 {q.b2}; "
              "formats match the core")
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from nsfpga import api

    found = api.list_scenarios()
    if args.json:
        print(json.dumps([{"name": s.name, "description": s.description, "file": str(s.file)}
                          for s in found], indent=2))
        return 0
    width = max(len(s.name) for s in found)
    for s in found:
        print(f"{s.name:<{width}}  {s.description}")
    print(f"\n(files in {found[0].file.parent}; --scenario NAME or --scenario FILE.toml)")
    return 0


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "fit": _cmd_fit, "seek": _cmd_seek, "record": _cmd_record,
    "load-weights": _cmd_load_weights,
    "allan": cmd_allan,
    "scenarios": _cmd_scenarios,
}


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """A warning on the command line is one line on stderr, without Python's source echo."""
    del category, filename, lineno, file, line
    print(f"{PROG}: warning: {message}", file=sys.stderr, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``nsfpga`` with argv (default sys.argv[1:]); returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return int(COMMANDS[args.command](args) or 0)
    except SystemExit as exc:
        code: Any = exc.code
        if code is None:
            return 0
        if isinstance(code, int):
            return code
        print(code, file=sys.stderr)
        return 1
    except NsfpgaError as exc:
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of stdout went away (e.g. '| head'): stop quietly.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except OSError:
            pass
        return 1
    except Exception as exc:  # noqa: BLE001 - never a traceback for the user
        if os.environ.get("NSFPGA_DEBUG"):
            raise
        print(
            f"{PROG}: error: internal error: {type(exc).__name__}: {_one_line(exc)} "
            "(set NSFPGA_DEBUG=1 for a traceback)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
