# SPDX-License-Identifier: Apache-2.0
"""The Python API of nsfpga: everything the ``nsfpga`` command does, from Python.

Open an instrument (a serial port, ``socket://HOST:PORT`` or the simulated instrument),
identify it, run a seek with a :class:`~nsfpga.options.SeekPlan` and get a
:class:`SeekResult` (records, fit, on-chip values, the report), or a static recording with
a :class:`~nsfpga.options.RecordPlan` (:class:`RecordResult`, then
:func:`allan_deviation`); load a records CSV, fit it with a chosen estimator; train a BP
network and load it into the core::

    from nsfpga.api import Instrument, SeekPlan, SimOptions

    with Instrument.open(sim=SimOptions(heading_deg=87.3)) as inst:
        result = inst.seek(SeekPlan(positions=36))
    print(result.heading_deg, result.report["sigma_arcsec"])

See docs/python-api.md. The CLI (:mod:`nsfpga.cli`) is a thin layer over this module.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from nsfpga.driver import record as recording
from nsfpga.driver import seek as acquisition
from nsfpga.driver.device import Device, DeviceInfo, Record
from nsfpga.driver.transport import open_port
from nsfpga.errors import InputError
from nsfpga.estimation import bp_fit
from nsfpga.estimation.bp_fit import TrainedNetwork
from nsfpga.estimation.engines import DEFAULT_ENGINE, run_engine
from nsfpga.estimation.ls import Fit, fit_ls, fourier_heading, wrap_deg_diff
from nsfpga.estimation.models import (
    ModelFit,
    WindowTimes,
    fit_model,
    min_positions,
    plan_times,
)
from nsfpga.io.records import Records, RecordWriter, read_records
from nsfpga.io.report import build_result
from nsfpga.io.weights import Weights, format_differences, load_weights
from nsfpga.model import angle as angle_model
from nsfpga.model import bp
from nsfpga.options import (
    DEFAULT_BAUD,
    MAX_WINDOW_SAMPLES,
    BpOptions,
    Connection,
    ModelOptions,
    OptionError,
    RecordPlan,
    SeekPlan,
    SimOptions,
    check_method,
)
from nsfpga.sim.scenario import Scenario, ScenarioInfo, list_scenarios, load_scenario

Progress = Callable[[str], None]

__all__ = [
    "AllanResult", "BpOptions", "Connection", "FitResult", "Instrument", "ModelOptions",
    "RecordInterrupted", "RecordPlan", "RecordResult", "Scenario", "ScenarioInfo",
    "SeekInterrupted", "SeekPlan", "SeekResult", "SimOptions", "TrainedNetwork",
    "WindowTimes", "allan_deviation", "fit_records", "list_scenarios", "load_records",
    "load_scenario", "read_weights", "record_sim_options", "train_network",
]

# A static recording on the simulated instrument: each window this many clocks long (48
# SPI samples of 256 clocks, 12 sigma-delta samples of 1024), enough for the host to read
# one record over the simulator's UART (950 bits at 8 clocks a bit) while the next window
# fills, with room for the host's own latency (docs/scenarios.md, "Static recording").
RECORD_SIM_WINDOW_CLKS = 12_288
RECORD_LINK_MARGIN = 1.3  # a window must last this many record read-outs over the link


def _quiet(_msg: str) -> None:
    """The default progress callback: says nothing."""


class SeekInterrupted(KeyboardInterrupt):
    """Ctrl-C during a seek: the core was told to abort, the records so far are kept."""

    def __init__(self, records_file: Path, records_kept: int) -> None:
        super().__init__(f"interrupted; {records_kept} records kept in {records_file}")
        self.records_file = records_file
        self.records_kept = records_kept


class RecordInterrupted(KeyboardInterrupt):
    """Ctrl-C during a static recording: the core was told to abort, the windows so far are
    kept."""

    def __init__(self, records_file: Path, records_kept: int) -> None:
        super().__init__(f"interrupted; {records_kept} windows kept in {records_file}")
        self.records_file = records_file
        self.records_kept = records_kept


@dataclass
class SeekResult:
    """One seek: its records as they arrived, how it ended, and the report.

    ``report`` is the dict that ``nsfpga seek --json`` prints (None when fewer than 4
    positions arrived: nothing to fit); ``fit`` the host's least-squares fit of the records
    (the chosen model's, a :class:`~nsfpga.estimation.models.ModelFit`, unless ``ls``);
    ``network`` the BP network trained on them (``method`` bp or all).
    """

    records: list[Record]
    records_file: Path
    complete: bool
    reason: str
    positions: int  # the plan's positions
    source: str  # "sim" or "serial"
    report: dict[str, Any] | None = None
    fit: Fit | None = None
    network: TrainedNetwork | None = None
    onchip_heading_deg: float | None = None
    onchip_exact_heading_deg: float | None = None
    truth: dict[str, Any] = field(default_factory=dict)

    @property
    def heading_deg(self) -> float | None:
        """The least-squares heading of the chosen model, degrees [0, 360) (None without a
        fit)."""
        return None if self.fit is None else self.fit.heading_deg

    @property
    def ok(self) -> bool:
        """The seek completed, was fitted, and the BP fit (if asked for) did not fail."""
        return self.complete and self.report is not None and not self.report.get("bp_error")


@dataclass
class FitResult:
    """The fit of one records file: the report (``nsfpga fit --json``), the LS fit and the
    BP network when one was trained."""

    report: dict[str, Any]
    fit: Fit
    network: TrainedNetwork | None = None

    @property
    def heading_deg(self) -> float:
        return self.fit.heading_deg


@dataclass
class RecordResult:
    """One static recording: where its windows went, how many, how it ended.

    ``report`` is the dict that ``nsfpga record --json`` prints: records_file, windows
    (received), duration_s (their instrument seconds), window_s, window_samples, dropped,
    complete (the recording ran to its end), ok, status, source, wall_s, windows_per_s, and
    on the simulated instrument the scenario and the truth of its gyro terms. ``ok``:
    complete with every window, back to back, none dropped (what :func:`allan_deviation`
    needs).
    """

    records_file: Path
    windows: int
    windows_planned: int
    window_s: float
    window_samples: int
    dropped: int
    complete: bool
    reason: str
    source: str
    wall_s: float
    report: dict[str, Any] = field(default_factory=dict)
    truth: dict[str, Any] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        """Instrument seconds of the windows received."""
        return self.windows * self.window_s

    @property
    def ok(self) -> bool:
        return self.complete and self.dropped == 0 and self.windows == self.windows_planned


def record_sim_options(window_s: float | None = None, **kwargs: Any) -> SimOptions:
    """SimOptions for a static recording on the simulated instrument: windows of
    ``window_s`` instrument seconds (None: the scenario's) that are RECORD_SIM_WINDOW_CLKS
    clocks long, so that the host can keep up; ``kwargs`` are SimOptions' other fields
    (scenario, seed, noise_mv, adc, ...)."""
    from nsfpga.sim.instrument import SimProfile

    adc = kwargs.get("adc", "spi")
    samples = max(1, RECORD_SIM_WINDOW_CLKS // SimProfile(adc_frontend=adc).sample_period_clks)
    return SimOptions(window_s=window_s, window_samples=samples, **kwargs)


# ------------------------------------------------------------------------ instrument

class Instrument:
    """One instrument: a real one behind a serial port or socket, or the simulated one.

    Use :meth:`open` (as a context manager, or call :meth:`close`). ``device`` is the
    register-level :class:`~nsfpga.driver.device.Device` for anything this class does not
    wrap; ``info`` what :meth:`identify` read when the instrument was opened; ``simulator``
    the :class:`~nsfpga.sim.instrument.SimulatedInstrument` it started (None on a port).
    """

    def __init__(self, device: Device, *, source: str, closers: list[Any] | None = None,
                 truth: dict[str, Any] | None = None, progress: Progress | None = None,
                 sim: SimOptions | None = None, simulator: Any = None) -> None:
        self.device = device
        self.source = source
        self.simulator = simulator  # the SimulatedInstrument this instrument started, or None
        self._closers = list(closers or [])
        self._truth = dict(truth or {})
        self._progress = progress or _quiet
        self._sim = sim
        self.info: DeviceInfo = device.identify()

    @classmethod
    def open(cls, port: str | None = None, *, baud: int = DEFAULT_BAUD,
             sim: SimOptions | None = None, progress: Progress | None = None) -> Instrument:
        """Open the instrument on ``port``; without a port, build (once) and start the
        simulated instrument with ``sim`` (default :class:`SimOptions`: the ``paper``
        scenario)."""
        return cls.connect(Connection(port=port, baud=baud), sim=sim, progress=progress)

    @classmethod
    def connect(cls, connection: Connection, *, sim: SimOptions | None = None,
                progress: Progress | None = None) -> Instrument:
        """:meth:`open` with a :class:`~nsfpga.options.Connection`."""
        say = progress or _quiet
        closers: list[Any] = []
        try:
            if connection.port:
                link = open_port(connection.port, connection.baud)
                closers.append(link)
                return cls(Device(link), source="serial", closers=closers, progress=say)
            from nsfpga.sim.instrument import SimulatedInstrument

            opts = sim or SimOptions()
            instrument = SimulatedInstrument.from_scenario(opts.world(), opts.profile(),
                                                           progress=say)
            closers.append(instrument)
            instrument.start()
            link = open_port(instrument.port, connection.baud)
            closers.insert(0, link)
            return cls(Device(link), source="sim", closers=closers, truth=instrument.truth,
                       progress=say, sim=opts, simulator=instrument)
        except BaseException:
            for thing in closers:
                thing.close()
            raise

    def close(self) -> None:
        """Close the port and stop the simulated instrument (if one was started)."""
        closers, self._closers = self._closers, []
        for thing in closers:
            thing.close()

    def __enter__(self) -> Instrument:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    @property
    def truth(self) -> dict[str, Any]:
        """What the simulated instrument simulates (heading_deg, amplitude_v, ..., and the
        scenario's name); {} for a real instrument."""
        return dict(self._truth)

    def identify(self) -> DeviceInfo:
        """Read the core's identity and build parameters (ID, version, clock, CPR, formats)."""
        self.info = self.device.identify()
        return self.info

    # -------------------------------------------------------------------- seek
    def seek(self, plan: SeekPlan | None = None, *, method: str = "ls",
             bp_options: BpOptions | None = None, save: str | Path | None = None,
             plot: str | Path | None = None, weights_out: str | Path | None = None,
             progress: Progress | None = None,
             model: ModelOptions | str | None = None) -> SeekResult:
        """Run one seek of ``plan`` and fit it.

        Records go to a CSV in ``save`` (default: the user data folder) as they arrive.
        ``method`` ``bp`` or ``all`` also trains the BP network (``bp_options``), loads it
        into the core and sweeps it there; ``plot`` draws the fit, ``weights_out`` writes
        the network; ``model`` chooses the least-squares model of the heading
        (:class:`~nsfpga.options.ModelOptions` or its name; default ``ls``). A seek that
        is cut off returns with ``complete`` False and its records kept; Ctrl-C aborts the
        core's seek and raises :class:`SeekInterrupted`.
        """
        plan = plan or SeekPlan()
        bp_options = bp_options or BpOptions()
        model = _model_options(model)
        if model.model == "gls" and model.gyro_model is None and self._sim is None:
            raise OptionError("gyro_model", "is needed for model gls on a real instrument: "
                              "a scenario (name or .toml) or the JSON of nsfpga allan")
        need = min_positions(model.model, model.drift_degree, model.harmonics)
        if plan.positions < need:
            raise OptionError("positions", f"{plan.positions} are too few for model "
                              f"{model.model} (at least {need})")
        check_method(method)
        bp_fit.check_outputs(method, weights_out)
        say = progress or self._progress
        info = self.info
        use_sim = plan.timing == "sim" or (plan.timing is None and self.source == "sim")
        if use_sim:
            from nsfpga.sim.instrument import SimProfile

            profile = self._sim.profile() if self._sim is not None else SimProfile()
            timing = acquisition.sim_timing(profile, info, plan.positions)
        else:
            timing = acquisition.instrument_timing(plan, info)
        acquisition.configure(self.device, info, plan.positions, timing)
        meta: dict[str, Any] = {"positions": plan.positions,
                                "window_samples": timing.window_samples}
        meta.update(self._instrument_time(plan))
        if self._truth:
            meta["truth_heading_deg"] = self._truth.get("heading_deg")
            if self._truth.get("scenario") is not None:
                meta["scenario"] = self._truth["scenario"]
        writer = RecordWriter(self.source, cpr=info.cpr, adc_fs_v=info.adc_fs_v,
                              adc_bits=info.sample_width, folder=save, meta=meta)
        say(f"seek: {plan.positions} positions, records -> {writer.path}")
        try:
            got = acquisition.run_seek(self.device, info, plan.positions, timing, writer, say)
        except KeyboardInterrupt:
            writer.finish("incomplete: interrupted")
            raise SeekInterrupted(writer.path, writer.rows_written) from None
        writer.finish("complete" if got.complete else f"incomplete: {got.reason}")
        result = SeekResult(records=got.records, records_file=writer.path,
                            complete=got.complete, reason=got.reason,
                            positions=plan.positions, source=self.source,
                            onchip_heading_deg=got.onchip_heading_deg,
                            onchip_exact_heading_deg=got.onchip_exact_heading_deg,
                            truth=self.truth)
        if len(got.records) >= 4:
            self._report(result, method, bp_options, plot, weights_out, say, model, meta)
        return result

    def _instrument_time(self, plan: SeekPlan) -> dict[str, float]:
        """The seek's timing in instrument seconds for the records' metadata (the drift and
        gls models' time axis): the simulated world's move, settle and window; on a real
        instrument the plan's settle (the move and the window are not known here)."""
        if self._sim is not None:
            t = self._sim.world().turntable
            return {"index_s": t.index_s, "settle_s": t.settle_s, "window_s": t.window_s}
        return {"settle_s": plan.settle_s}

    def _report(self, result: SeekResult, method: str, opts: BpOptions,
                plot: str | Path | None, weights_out: str | Path | None,
                say: Progress, model: ModelOptions | None = None,
                meta: dict[str, Any] | None = None) -> None:
        """The seek's report: the LS fit and on-chip checks, and for bp/all the BP fit
        trained on the host, loaded into the core and swept there."""
        info, recs = self.info, result.records
        fit, report = evaluate(recs, info, result.onchip_heading_deg,
                               result.onchip_exact_heading_deg)
        theta = angle_model.turn_to_radians(
            angle_model.count_to_angle(np.array([r.encoder for r in recs], dtype=np.int64),
                                       info.cpr))
        gyro_v = np.array([r.sum_y / r.n * info.lsb_v for r in recs], dtype=float)
        with_residual = any(r.flags & acquisition.FLAG_RESIDUAL for r in recs)
        if method != "ls" or with_residual:
            report.update(acquisition.record_residuals(recs, info, self.device.bp_format()))
        if method != "ls":
            say(f"BP: training a 1:{opts.hidden}:1 network ({opts.trainer}, "
                f"{opts.epochs} epochs) on {len(recs)} positions")
        net = bp_fit.add_to_report(report, theta, gyro_v, fit_ls(theta, gyro_v), method, opts,
                                   info, plot=plot, weights_out=weights_out)
        if net is not None:
            say("BP: loading the network into the core and sweeping it")
            report.update(acquisition.onchip_bp(self.device, info, net.qnet))
            report["bp_onchip_minus_quantised_arcsec"] = wrap_deg_diff(
                report["bp_onchip_heading_deg"], report["bp_quantised_heading_deg"]) * 3600.0
        model = model or ModelOptions()
        if model.model != "ls":
            world = self._sim.world() if self._sim is not None else None
            fit = _fit_model(theta, gyro_v, model, meta or {}, world)
        _apply_model(report, fit)
        report.update(source=result.source, records_file=str(result.records_file),
                      complete=result.complete, positions=len(recs))
        if result.truth:
            report["truth_heading_deg"] = result.truth.get("heading_deg")
            if result.truth.get("scenario") is not None:
                report["scenario"] = result.truth["scenario"]
            report["error_arcsec"] = wrap_deg_diff(report["heading_deg"],
                                                   result.truth["heading_deg"]) * 3600.0
        result.report, result.fit, result.network = report, fit, net

    # -------------------------------------------------------------------- static recording
    def record(self, plan: RecordPlan, *, save: str | Path | None = None,
               progress: Progress | None = None) -> RecordResult:
        """Record windows back to back with the turntable held (CTRL.RECORD) for at least
        ``plan.duration_s`` instrument seconds.

        The windows go to a CSV in ``save`` (default: the user data folder) as they arrive:
        a seek's records format whose header says ``mode=static`` and carries ``window_s``
        and, where known, ``scale_v_per_deg_h``, for :func:`allan_deviation`; the index
        column is the window number, t_s the window's start in instrument seconds. A real
        instrument's window is round(window_s x plan.sample_rate_hz) samples (default
        0.5 s); the simulated instrument's is the samples its ADC makes in window_s (its
        rate is SimOptions' window_samples / window_s; None: one of its windows). A window
        the host cannot read before the next ends is refused (InputError), on the serial
        link's speed or the simulator's UART; open the simulated instrument with
        :func:`record_sim_options`. A recording that is cut off returns with ``complete``
        False and its windows kept; Ctrl-C aborts the core's recording and raises
        :class:`RecordInterrupted`.
        """
        say = progress or self._progress
        info = self.info
        recording.check_core(info)
        timing, meta = self._record_timing(plan)
        writer = RecordWriter(self.source, cpr=info.cpr, adc_fs_v=info.adc_fs_v,
                              adc_bits=info.sample_width, folder=save, meta=meta,
                              prefix="record")
        say(f"record: {timing.windows} windows of {timing.window_s:g} s "
            f"({timing.window_samples} samples), records -> {writer.path}")
        t0 = time.monotonic()
        try:
            recording.configure_record(self.device, info, timing)
            got = recording.run_record(self.device, info, timing, writer, say)
        except KeyboardInterrupt:
            writer.finish("incomplete: interrupted", windows_received=writer.rows_written)
            raise RecordInterrupted(writer.path, writer.rows_written) from None
        except BaseException as exc:
            writer.finish(f"incomplete: {exc}")
            raise
        wall = time.monotonic() - t0
        if not got.complete:
            status = f"incomplete: {got.reason}"
        elif got.dropped:
            status = (f"incomplete: {got.dropped} of {timing.windows} windows dropped (the "
                      "host did not read the records as fast as the windows came)")
        else:
            status = "complete"
        writer.finish(status, windows_received=got.windows, dropped=got.dropped,
                      wall_s=round(wall, 3))
        result = RecordResult(records_file=writer.path, windows=got.windows,
                              windows_planned=timing.windows, window_s=timing.window_s,
                              window_samples=timing.window_samples, dropped=got.dropped,
                              complete=got.complete, reason=got.reason, source=self.source,
                              wall_s=wall, truth=self.truth)
        result.report = {
            "records_file": str(writer.path), "windows": got.windows,
            "duration_s": result.duration_s, "window_s": timing.window_s,
            "window_samples": timing.window_samples, "windows_planned": timing.windows,
            "dropped": got.dropped, "flagged_windows": got.flagged,
            "complete": got.complete, "ok": result.ok, "status": status,
            "source": self.source, "wall_s": wall,
            "windows_per_s": got.windows / wall if wall > 0 else None,
            **{k: v for k, v in meta.items()
               if k in ("scenario", "sample_rate_hz", "scale_v_per_deg_h") or
               k.startswith("truth_")}}
        if not got.complete:
            result.report["reason"] = got.reason
        return result

    def _record_timing(self, plan: RecordPlan) -> tuple[recording.RecordTiming, dict[str, Any]]:
        """The recording's windows in the core's samples, and the records file's header."""
        meta: dict[str, Any] = {"mode": "static"}
        scale = plan.scale_v_per_deg_h
        sim = self.simulator
        if sim is not None:
            world, profile = sim.scenario, sim.profile
            rate = profile.window_samples / world.turntable.window_s
            window_s = world.turntable.window_s if plan.window_s is None else plan.window_s
            samples = max(1, round(window_s * rate))
            clks = samples * profile.sample_period_clks
            need = recording.RECORD_LINK_BITS * profile.clks_per_bit * RECORD_LINK_MARGIN
            if clks < need:
                raise InputError(
                    f"a window of {window_s:g} s is {samples} samples of the simulated "
                    f"instrument ({clks} clocks), shorter than the {need:.0f} clocks the host "
                    "needs to read a record over its UART: open it with "
                    "record_sim_options(window_s=...)")
            wall = 30.0
            if scale is None:
                scale = world.gyro.scale_v_per_deg_h
            meta["scenario"] = world.name
            meta["truth_arw_deg_rt_h"] = (world.noise_mv * 1e-3 / world.gyro.scale_v_per_deg_h
                                          * math.sqrt(world.turntable.window_s) / 60.0)
            for key in ("bias_instability_deg_h", "rrw_deg_h_rt_h", "drift_deg_h_per_h"):
                meta[f"truth_{key}"] = getattr(world.gyro, key)
        else:
            rate = plan.sample_rate_hz
            window_s = 0.5 if plan.window_s is None else plan.window_s
            samples = round(window_s * rate)
            if not 1 <= samples <= MAX_WINDOW_SAMPLES:
                raise InputError(f"a window of {window_s:g} s at {rate:g} samples/s is "
                                 f"{samples} samples; the core takes 1..{MAX_WINDOW_SAMPLES}")
            baud = int(getattr(self.device.link, "baudrate", DEFAULT_BAUD) or DEFAULT_BAUD)
            need_s = recording.link_window_s(baud) * RECORD_LINK_MARGIN
            if samples / rate < need_s:
                raise InputError(f"a window of {samples / rate:g} s is shorter than the "
                                 f"{need_s * 1e3:.1f} ms the host needs to read a record at "
                                 f"{baud} baud: windows would be dropped")
            wall = samples / rate + 10.0
        window_s = samples / rate
        windows = plan.windows(window_s)
        meta.update(windows=windows, window_s=window_s, window_samples=samples,
                    sample_rate_hz=rate)
        if scale is not None:
            meta["scale_v_per_deg_h"] = scale
        if self._truth:
            meta["truth_heading_deg"] = self._truth.get("heading_deg")
        return recording.RecordTiming(window_samples=samples, windows=windows,
                                      window_s=window_s, record_wall_s=wall), meta

    # -------------------------------------------------------------------- network
    def load_network(self, network: bp.QuantNet | Weights | str | Path) -> bp.QuantNet:
        """Load a quantised network (a QuantNet, a validated weights file, or its path)
        into the core's network block, after checking it against the core's formats.

        Raises InputError (nothing written) when the network does not fit the core."""
        if isinstance(network, str | Path):
            network = load_weights(network)
        qnet = network.qnet if isinstance(network, Weights) else network
        fmt = self.device.bp_format()
        diff = format_differences(qnet.fmt, fmt)
        if diff:
            raise InputError(f"the network's bp_format differs from the core's ({diff}): "
                             "the RTL was not built for these weights")
        if qnet.hidden > fmt.nmax:
            raise InputError(f"the network has {qnet.hidden} neurons; the core holds "
                             f"{fmt.nmax}")
        self.device.load_weights(qnet)
        return qnet


def evaluate(records: list[Record], info: DeviceInfo, onchip_heading_deg: float | None,
             onchip_exact_heading_deg: float | None) -> tuple[Fit, dict[str, Any]]:
    """The host's LS fit of a seek's records and the cross-check of the on-chip heading."""
    encoder = np.array([r.encoder for r in records], dtype=np.int64)
    theta = 2.0 * np.pi * encoder / info.cpr
    gyro_v = np.array([r.sum_y / r.n * info.lsb_v for r in records], dtype=float)
    fit = fit_ls(theta, gyro_v)
    out: dict[str, Any] = fit.as_dict()
    out["onchip_heading_deg"] = onchip_heading_deg
    out["onchip_exact_heading_deg"] = onchip_exact_heading_deg
    if onchip_exact_heading_deg is not None:
        out["onchip_exact_minus_host_arcsec"] = wrap_deg_diff(
            onchip_exact_heading_deg, out["heading_deg"]) * 3600.0
    host_formula, _, _ = fourier_heading(theta, np.array([r.sum_y for r in records],
                                                         dtype=float))
    out["host_formula_heading_deg"] = host_formula
    if onchip_heading_deg is not None:
        out["onchip_minus_host_arcsec"] = wrap_deg_diff(onchip_heading_deg,
                                                        host_formula) * 3600.0
    out["flagged_positions"] = sum(1 for r in records if r.flags)
    out["max_spread_counts"] = max((r.spread for r in records), default=0)
    return fit, out


# ------------------------------------------------------------------------ files

def load_records(path: str | Path, cpr: int | None = None) -> Records:
    """Read a records CSV: a saved seek, or any CSV with ``encoder`` (counts) and
    ``gyro_v`` (volts) columns; ``cpr`` overrides the file's ``# cpr=`` metadata."""
    return read_records(path, cpr=cpr)


def read_weights(path: str | Path) -> Weights:
    """Read and validate a BP weights file (written by a fit or seek with ``weights_out``)."""
    return load_weights(path)


def _meta_float(meta: dict[str, str], key: str) -> float | None:
    try:
        value = float(meta[key])
    except (KeyError, ValueError):
        return None
    return value if math.isfinite(value) else None


def fit_records(records: Records | str | Path, *, method: str = "ls",
                engine: str = DEFAULT_ENGINE, bp_options: BpOptions | None = None,
                plot: str | Path | None = None, weights_out: str | Path | None = None,
                progress: Progress | None = None, model: ModelOptions | str | None = None,
                window_times: WindowTimes | None = None) -> FitResult:
    """Fit the heading of a records file (or loaded :class:`Records`).

    method: ``ls`` least squares with a bias term; ``bp`` / ``all`` also the BP network.
    engine: who evaluates the on-chip heading formula on the windows: ``float`` (float64),
    ``model`` (the bit-exact model) or ``rtl`` (the Verilated RTL, built once).
    model: the least-squares model of the heading (:class:`~nsfpga.options.ModelOptions`
    or its name; default ``ls``, the fit as before); window_times: each record's window in
    instrument time for the drift and gls models (default: from the plan in the records'
    metadata, :func:`records_window_times`).
    """
    model = _model_options(model)
    check_method(method)
    bp_fit.check_outputs(method, weights_out)
    if not isinstance(records, Records):
        records = read_records(records)
    where = str(records.path)
    try:
        fit = fit_ls(records.theta_rad, records.gyro_v)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    ls_fit = fit
    if model.model != "ls":
        try:
            fit = _fit_model(records.theta_rad, records.gyro_v, model, records.meta, None,
                             window_times)
        except OptionError:
            raise
        except InputError as exc:
            raise InputError(f"{where}: {exc}") from None
    engine_keys = run_engine(engine, records, ls_fit.heading_deg, progress=progress)
    meta = records.meta
    report = build_result(
        fit, source="file", records_file=where,
        onchip_heading_deg=_meta_float(meta, "onchip_heading_deg"),
        host_formula_heading_deg=_meta_float(meta, "host_formula_heading_deg"),
        truth_heading_deg=_meta_float(meta, "truth_heading_deg"),
        complete=records.complete, status=records.status, **engine_keys)
    _apply_model(report, fit)
    adc = (_meta_float(meta, "adc_fs_v") or 10.0, int(_meta_float(meta, "adc_bits") or 24))
    try:
        net = bp_fit.add_to_report(report, records.theta_rad, records.gyro_v, ls_fit, method,
                                   bp_options or BpOptions(), adc, plot=plot,
                                   weights_out=weights_out)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    return FitResult(report=report, fit=fit, network=net)


# ------------------------------------------------------------------------ models

PAPER_TIMING_S = {"index_s": 0.2, "settle_s": 2.5, "window_s": 0.5}  # the paper's plan


def _model_options(model: ModelOptions | str | None) -> ModelOptions:
    if model is None:
        return ModelOptions()
    if isinstance(model, str):
        return ModelOptions(model=model)
    if not isinstance(model, ModelOptions):
        raise OptionError("model", f"must be a model name or ModelOptions, got {model!r}")
    return model


def _meta_scenario(meta: Mapping[str, Any]) -> Scenario | None:
    name = meta.get("scenario")
    if not name:
        return None
    try:
        return load_scenario(str(name))
    except InputError:
        return None


def records_window_times(meta: Mapping[str, Any], n: int,
                         world: Scenario | None = None) -> WindowTimes:
    """Each record's window in instrument time, from the plan: index_s, settle_s and
    window_s from the records' metadata (a seek writes them), else from the simulated
    world (``world``, or the scenario the metadata names), else the paper's 0.2 / 2.5 /
    0.5 s; the records in the order they came, one position after another.

    The records carry no instrument time of their own (the simulated instrument's sample
    counter runs on its compressed clock), so this is the plan's time, computed."""
    world = world or _meta_scenario(meta)
    values: dict[str, float] = {}
    whence: dict[str, str] = {}
    for key, paper_value in PAPER_TIMING_S.items():
        got = _meta_float(dict(meta), key)
        if got is not None:
            values[key], whence[key] = got, "records"
        elif world is not None:
            values[key], whence[key] = getattr(world.turntable, key), f"scenario {world.name}"
        else:
            values[key], whence[key] = paper_value, "the paper's"
    origins = sorted(set(whence.values()))
    text = (f"plan: {values['index_s']:g} s index + {values['settle_s']:g} s settle + "
            f"{values['window_s']:g} s window per position ({', '.join(origins)}), "
            "records in arrival order")
    return plan_times(n, values["index_s"], values["settle_s"], values["window_s"], text)


def _fit_model(theta: Any, y: Any, opts: ModelOptions, meta: Mapping[str, Any],
               world: Scenario | None, times: WindowTimes | None = None) -> ModelFit:
    """The fit of ``opts.model``: the window times from the plan, the gyro description
    given or the simulated world's (the scenario the records name)."""
    n = int(np.asarray(theta).size)
    times = times or records_window_times(meta, n, world)
    noise = opts.noise()
    if noise is None and opts.model in ("gls", "auto"):
        from nsfpga.estimation.gyro_covariance import from_scenario

        scen = world or _meta_scenario(meta)
        if scen is not None:
            noise = from_scenario(scen)
        elif opts.model == "gls":
            raise OptionError("gyro_model", "is needed for model gls: a scenario (name or "
                              ".toml) or the JSON of nsfpga allan")
    return fit_model(theta, y, opts.model, drift_degree=opts.drift_degree,
                     harmonics=opts.harmonics, criterion=opts.criterion, times=times,
                     noise=noise)


def _apply_model(report: dict[str, Any], fit: Fit) -> None:
    """The model's keys in the report: for ``ls`` its name and terms beside today's keys;
    for the others the model's heading, sigma, curve and residuals replace the LS ones
    (``ls_heading_deg`` keeps the LS heading)."""
    if isinstance(fit, ModelFit):
        report.update(fit.as_dict())
    else:
        report.update(model="ls", model_terms=["bias", "cos", "sin"])


def train_network(theta_rad: Any, y_v: Any, options: BpOptions | None = None, *,
                  adc_fs_v: float = 10.0, adc_bits: int = 24) -> TrainedNetwork:
    """Train the paper's 1:N:1 network on (theta [rad], y [V]) and quantise it for the
    core's bp_infer (ADC full scale ``adc_fs_v``, ``adc_bits`` word). The result's
    ``qnet`` goes to :meth:`Instrument.load_network`, its ``weights`` to
    :func:`nsfpga.io.weights.save_weights`."""
    return bp_fit.train_network(theta_rad, y_v, options or BpOptions(), (adc_fs_v, adc_bits))


# ------------------------------------------------------------------------ Allan deviation

@dataclass
class AllanResult:
    """The Allan deviation of a static recording and its fitted noise terms: ``report`` is
    what ``nsfpga allan --json`` prints (a gyro description later commands accept)."""

    report: dict[str, Any]
    fit: Any  # nsfpga.estimation.allan.AllanFit


def allan_deviation(recording: str | Path, *, scale_v_per_deg_h: float | None = None,
                    window_s: float | None = None, plot: str | Path | None = None
                    ) -> AllanResult:
    """The overlapping Allan deviation of a static recording's rate and the fit of its
    ARW, bias instability, RRW and drift (nsfpga.estimation.allan).

    The rate is in deg/h when a scale factor is known (this argument, else the file's
    ``scale_v_per_deg_h`` metadata), else in volts; the window length is this argument, else
    the file's ``window_s`` metadata. The windows must be back to back: a gap (from the
    tstamp and n columns) or a dropped window is an InputError.
    """
    from nsfpga.driver import regfields
    from nsfpga.estimation import allan
    from nsfpga.io.records import read_static

    rec = read_static(recording)
    where = str(rec.path)
    tau0 = window_s if window_s is not None else rec.meta_float("window_s")
    if tau0 is None:
        raise InputError(f"{where}: no window length (metadata window_s): give it "
                         "(--window-s)")
    if not (math.isfinite(tau0) and tau0 > 0):
        raise InputError(f"the window length must be > 0 s, got {tau0}")
    scale = scale_v_per_deg_h if scale_v_per_deg_h is not None else \
        rec.meta_float("scale_v_per_deg_h")
    if scale is not None and not (math.isfinite(scale) and scale > 0):
        raise InputError(f"the scale factor must be > 0 V per deg/h, got {scale}")
    gaps = rec.gaps()
    if gaps:
        raise InputError(f"{where}: window {gaps[0]} does not start where window "
                         f"{gaps[0] - 1} ended ({len(gaps)} gaps): the Allan deviation "
                         "needs windows back to back")
    try:
        dropped = regfields.bit("REC_0", "FLAG_DROPPED")
    except KeyError:  # a core without static recording
        dropped = 0
    if dropped and rec.flags is not None and (rec.flags & dropped).any():
        k = int(np.nonzero(rec.flags & dropped)[0][0])
        raise InputError(f"{where}: windows were dropped before window {k}: the Allan "
                         "deviation needs windows back to back")
    unit = "deg/h" if scale is not None else "V"
    rate = rec.gyro_v / scale if scale is not None else rec.gyro_v
    try:
        fit = allan.fit_terms(allan.allan_curve(rate, tau0), unit)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    report: dict[str, Any] = {
        "records_file": where, "windows": int(rate.size), "window_s": float(tau0),
        "duration_s": float(rate.size * tau0), "scale_v_per_deg_h": scale,
        "status": rec.status, **allan.report(fit)}
    if plot:
        from nsfpga.io.plot import plot_allan

        plot_allan(plot, fit, title=f"{Path(where).name}: {rate.size} windows of {tau0:g} s")
        report["plot_file"] = str(plot)
    return AllanResult(report=report, fit=fit)
