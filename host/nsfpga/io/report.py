# SPDX-License-Identifier: Apache-2.0
"""Reports of a heading result: degrees-minutes-seconds, a text report and a JSON report.

A *result* is a plain dict (see :func:`build_result` and :data:`JSON_KEYS`): the fit's
scalars plus where the data came from and, when known, the on-chip heading, the host
float64 evaluation of the on-chip formula and the simulated truth.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from nsfpga.estimation.ls import Fit, wrap_deg_diff

JSON_KEYS = (
    "heading_deg",
    "sigma_arcsec",
    "positions",
    "method",
    "amplitude_v",
    "bias_v",
    "residual_std_v",
    "residual_sum_v",
    "onchip_heading_deg",
    "host_formula_heading_deg",
    "source",
    "records_file",
    "truth_heading_deg",
    "complete",
)
"""Keys every JSON report has (truth_heading_deg only when known), in this order."""

SOURCES = ("sim", "serial", "file")


def build_result(
    fit: Fit,
    *,
    source: str,
    records_file: str | None = None,
    onchip_heading_deg: float | None = None,
    host_formula_heading_deg: float | None = None,
    truth_heading_deg: float | None = None,
    complete: bool = True,
    status: str | None = None,
    **extra: Any,
) -> dict[str, Any]:
    """The result dict of one fit, ready for :func:`text_report` / :func:`json_report`.

    source: "sim", "serial" or "file"; status: the records' status text (e.g.
    "incomplete: timeout"); extra keys are carried into the JSON as they are.
    """
    if source not in SOURCES:
        raise ValueError(f"source must be one of {SOURCES}, got {source!r}")
    result: dict[str, Any] = fit.as_dict()
    result.update(
        onchip_heading_deg=onchip_heading_deg,
        host_formula_heading_deg=host_formula_heading_deg,
        source=source,
        records_file=None if records_file is None else str(records_file),
        truth_heading_deg=truth_heading_deg,
        complete=bool(complete),
        status=status if status is not None else ("complete" if complete else None),
    )
    result.update(extra)
    return result


def format_dms(deg: float, decimals: int = 1) -> str:
    """An angle in [0, 360) as degrees, minutes, seconds, e.g. ``194° 55' 05.2"``.

    Rounds once, in units of the last seconds digit, and carries into minutes and degrees;
    angles are wrapped to [0, 360), so 359.99999 (and 360) print as ``0° 00' 00.0"``.
    """
    if decimals < 0:
        raise ValueError("decimals must be >= 0")
    value = float(deg)
    if not math.isfinite(value):
        return str(value)
    scale = 10**decimals
    full_turn = 360 * 3600 * scale
    units = round(value * 3600.0 * scale) % full_turn
    sec_units = units % (60 * scale)
    minutes_total = units // (60 * scale)
    d, m = divmod(minutes_total, 60)
    whole, frac = divmod(sec_units, scale)
    sec = f"{whole:02d}" + (f".{frac:0{decimals}d}" if decimals else "")
    return f"{d}° {m:02d}' {sec}\""


def _num(value: Any) -> float | None:
    """A finite float, or None (for missing, null or non-finite values)."""
    if value is None or isinstance(value, bool):
        return None
    try:
        f = float(value)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _derived(result: Mapping[str, Any]) -> dict[str, float | None]:
    """Differences in arcsec: on-chip vs host formula, fit and on-chip vs truth."""
    heading = _num(result.get("heading_deg"))
    onchip = _num(result.get("onchip_heading_deg"))
    host = _num(result.get("host_formula_heading_deg"))
    truth = _num(result.get("truth_heading_deg"))

    def diff(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else wrap_deg_diff(a, b) * 3600.0

    return {
        "onchip_minus_host_arcsec": diff(onchip, host),
        "error_arcsec": diff(heading, truth),
        "onchip_error_arcsec": diff(onchip, truth),
    }


def _volts(value: Any) -> str:
    v = _num(value)
    if v is None:
        return "n/a"
    a = abs(v)
    if a == 0.0 or a >= 0.1:
        return f"{v:.6f} V"
    if a >= 1e-4:
        return f"{v * 1e3:.4f} mV"
    if a >= 1e-7:
        return f"{v * 1e6:.3f} uV"
    return f"{v:.3g} V"


def _arcsec(value: float | None, signed: bool = True) -> str:
    if value is None:
        return "n/a"
    return f'{value:+.3f}"' if signed else f'{value:.3f}"'


def text_report(result: Mapping[str, Any]) -> str:
    """A human-readable multi-line report of a result dict."""
    lines: list[str] = []
    heading = _num(result.get("heading_deg"))
    sigma = _num(result.get("sigma_arcsec"))
    if heading is None:
        lines.append("heading            n/a")
    else:
        sig = f' ± {sigma:.1f}" (1 sigma)' if sigma is not None else ""
        lines.append(f"heading            {format_dms(heading)}{sig}   = {heading:.6f} deg")
    lines.append(f"method             {result.get('method', 'n/a')}")
    lines.append(f"positions          {result.get('positions', 'n/a')}")
    lines.append(f"amplitude          {_volts(result.get('amplitude_v'))}")
    lines.append(f"bias               {_volts(result.get('bias_v'))}")
    lines.append(f"residual std       {_volts(result.get('residual_std_v'))}")
    lines.append(f"residual sum       {_volts(result.get('residual_sum_v'))}")

    lines += _model_lines(result)
    lines += _methods_lines(result)

    der = _derived(result)
    onchip = _num(result.get("onchip_heading_deg"))
    host = _num(result.get("host_formula_heading_deg"))
    if onchip is not None:
        lines.append(f"on-chip heading    {format_dms(onchip, 3)}   = {onchip:.6f} deg")
    if host is not None:
        lines.append(f"host formula       {format_dms(host, 3)}   = {host:.6f} deg (float64)")
    if der["onchip_minus_host_arcsec"] is not None:
        lines.append(f"on-chip - host     {_arcsec(der['onchip_minus_host_arcsec'])}")
    exact = _num(result.get("onchip_exact_heading_deg"))
    if exact is not None:
        lines.append(f"exact LS, chip sums {format_dms(exact, 3)}  = {exact:.6f} deg "
                     "(normal equations from the on-chip sums)")
    truth = _num(result.get("truth_heading_deg"))
    if truth is not None:
        lines.append(f"truth (simulated)  {format_dms(truth)}   = {truth:.6f} deg")
        err = der["error_arcsec"]
        if err is not None:
            in_sigma = f" ({err / sigma:+.2f} sigma)" if sigma else ""
            lines.append(f"error              {_arcsec(err)}{in_sigma}")
        if der["onchip_error_arcsec"] is not None:
            lines.append(f"on-chip error      {_arcsec(der['onchip_error_arcsec'])}")
    if result.get("scenario"):
        lines.append(f"scenario           {result['scenario']} (simulated world)")
    if result.get("source") is not None:
        lines.append(f"source             {result['source']}")
    if result.get("records_file"):
        lines.append(f"records file       {result['records_file']}")
    complete = result.get("complete", True)
    status = result.get("status")
    if not complete:
        why = f" ({status})" if status and status != "complete" else ""
        lines.append(f"WARNING            the records are incomplete{why}")
    return "\n".join(lines) + "\n"


def _model_lines(result: Mapping[str, Any]) -> list[str]:
    """The least-squares model, when it is not plain ``ls``: its terms, how it was
    chosen, and for gls how well the gyro description fits the residuals."""
    model = result.get("model")
    if not model or (model == "ls" and "model_choice" not in result):
        return []
    terms = ", ".join(str(t) for t in result.get("model_terms") or [])
    rows = [f"model              {model} ({terms})"]
    choice = result.get("model_choice")
    if isinstance(choice, Mapping) and choice.get("why"):
        rows.append(f"model choice       {choice.get('requested', 'auto')}: {choice['why']}")
    degree = result.get("drift_degree_choice")
    if isinstance(degree, Mapping) and degree.get("why"):
        rows.append(f"drift degree       {degree['why']}")
    chi2 = _num(result.get("gls_chi2_dof"))
    if chi2 is not None:
        gyro = result.get("gyro_model")
        src = gyro.get("source") if isinstance(gyro, Mapping) else None
        rows.append(f"gls chi2/dof       {chi2:.3f} (1 when the gyro description"
                    f"{' (' + str(src) + ')' if src else ''} fits the residuals)")
    if result.get("time_axis") and model in ("drift", "gls"):
        rows.append(f"time axis          {result['time_axis']}")
    ls = _num(result.get("ls_heading_deg"))
    heading = _num(result.get("heading_deg"))
    if ls is not None and heading is not None and model != "ls":
        rows.append(f"plain LS heading   {format_dms(ls)}   = {ls:.6f} deg   (model - LS "
                    f"{_arcsec(wrap_deg_diff(heading, ls) * 3600.0)})")
    return rows


def _methods_lines(result: Mapping[str, Any]) -> list[str]:
    """LS beside BP (``--method bp|all``): each heading with its residual sum and std."""
    bp = _num(result.get("bp_heading_deg"))
    if result.get("bp_error"):
        return [f"BP fit             failed: {result['bp_error']}"]
    if bp is None:
        return []
    ls = _num(result.get("ls_heading_deg"))
    rows = []
    if ls is not None:
        rows.append(f"LS heading         {format_dms(ls)}   = {ls:.6f} deg   residual sum "
                    f"{_volts(result.get('ls_residual_sum_v'))}, std "
                    f"{_volts(result.get('ls_residual_std_v'))}")
    rows.append(f"BP heading         {format_dms(bp)}   = {bp:.6f} deg   residual sum "
                f"{_volts(result.get('bp_residual_sum_v'))}, std "
                f"{_volts(result.get('bp_residual_std_v'))}")
    if result.get("fit_method") == "bp":
        rows.reverse()
    if ls is not None:
        rows.append(f"BP - LS            {_arcsec(wrap_deg_diff(bp, ls) * 3600.0)}")
    rows.append(f"BP network         1:{result.get('bp_hidden')}:1, {result.get('bp_trainer')}, "
                f"{result.get('bp_epochs_run')} of {result.get('bp_epochs')} epochs "
                f"({result.get('bp_stop', 'n/a')})")
    peak = _num(result.get("bp_peak_deg"))
    if peak is not None:
        rows.append(f"BP curve peak      {format_dms(peak)}   amplitude "
                    f"{_volts(result.get('bp_amplitude_v'))}")
    qh = _num(result.get("bp_quantised_heading_deg"))
    if qh is not None:
        dq = _arcsec(wrap_deg_diff(qh, bp) * 3600.0)
        rows.append(f"BP quantised       {format_dms(qh, 3)}   ({dq} from float64: the "
                    "FPGA's weights)")
    mh = _num(result.get("bp_model_heading_deg"))
    if mh is not None:
        dm = _arcsec(wrap_deg_diff(mh, bp) * 3600.0)
        rows.append(f"BP on-chip (model) {format_dms(mh, 3)}   ({dm} from float64: sweep + "
                    "CORDIC, bit-exact model)")
    return rows


def _jsonable(value: Any) -> Any:
    """Plain JSON values: numpy scalars to Python, non-finite floats to null."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        try:
            return _jsonable(value.item())
        except (TypeError, ValueError):
            pass
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return str(value)


def json_report(result: Mapping[str, Any]) -> str:
    """One JSON object: the :data:`JSON_KEYS` (truth only when known), the derived
    differences in arcsec, then any other keys of the result."""
    out: dict[str, Any] = {}
    for key in JSON_KEYS:
        if key == "truth_heading_deg" and _num(result.get(key)) is None:
            continue
        if key == "complete":
            out[key] = bool(result.get(key, True))
        else:
            out[key] = _jsonable(result.get(key))
    for key, value in _derived(result).items():
        if value is not None:
            out[key] = value
    for key, value in result.items():
        if key not in out and key not in JSON_KEYS:
            out[key] = _jsonable(value)
    return json.dumps(out, indent=2, allow_nan=False)
