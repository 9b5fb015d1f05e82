# SPDX-License-Identifier: Apache-2.0
"""Per-position records of a seek, as CSV: the writer a seek uses and the reader ``fit`` uses.

File format (``# nsfpga records v1``)::

    # nsfpga records v1
    # source=sim
    # cpr=460800
    # adc_fs_v=10.0
    # ...more # key=value metadata...
    index,encoder,gyro_v,t_s,n,sum_y,sum_y2,flags,spread,...,tstamp,residual
    0,0,3.1234,0.51,1000,123456789,987654321,0,0,...,52,
    ...
    # status=complete

gyro_v = sum_y / n * lsb in volts (lsb = adc_fs_v / 2^(adc_bits-1)), written with repr() so it
reads back to the identical float; t_s is seconds since the start of the seek.
"""

from __future__ import annotations

import csv
import math
import re
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import IO, Any

import numpy as np
import platformdirs

from nsfpga.errors import InputError

FORMAT_LINE = "# nsfpga records v1"
COLUMNS = ("index", "encoder", "gyro_v", "t_s", "n", "sum_y", "sum_y2", "flags", "spread",
           "y_min", "y_max", "saturated", "out_of_range", "tstamp", "residual")
DEFAULT_CPR = 460_800
DEFAULT_ADC_BITS = 24
DEFAULT_ADC_FS_V = 10.0  # a file without adc_fs_v metadata: the instrument's 10 V ADC
REQUIRED_COLUMNS = ("encoder", "gyro_v")

_KEY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")


def default_records_dir() -> Path:
    """Where seeks save their records unless told otherwise: <user data dir>/nsfpga/records."""
    return Path(platformdirs.user_data_dir("nsfpga")) / "records"


def _meta_value(value: Any) -> str:
    """A metadata value as one line of text (floats by repr, so they read back exactly)."""
    if isinstance(value, float | np.floating):
        text = repr(float(value))
    elif isinstance(value, datetime):
        text = value.isoformat()
    else:
        text = str(value)
    return " ".join(text.splitlines()).strip()


def _fmt_float(value: float) -> str:
    return repr(float(value))


class RecordWriter:
    """Writes one seek's records to CSV as they arrive (flushed row by row).

    Opened at the start of the seek: creates the folder and a unique file
    ``<prefix>-YYYYmmdd-HHMMSS-<source>.csv`` (prefix ``seek``, or ``record`` for a static
    recording; UTC; a ``-2``, ``-3`` ... suffix when taken),
    writes the metadata and the header. :meth:`write` appends one record, :meth:`finish`
    the final ``# status=...`` line. Used as a context manager it finishes with
    ``incomplete: <reason>`` when the block raises (``incomplete: interrupted`` on Ctrl-C).
    """

    def __init__(
        self,
        source: str,
        *,
        cpr: int,
        adc_fs_v: float,
        adc_bits: int = DEFAULT_ADC_BITS,
        folder: str | Path | None = None,
        meta: Mapping[str, Any] | None = None,
        started: datetime | None = None,
        prefix: str = "seek",
    ) -> None:
        if cpr <= 0:
            raise InputError(f"the encoder counts per revolution must be positive, got {cpr}")
        if adc_bits < 2:
            raise InputError(f"the ADC word must have at least 2 bits, got {adc_bits}")
        self.source = str(source)
        self.cpr = int(cpr)
        self.adc_fs_v = float(adc_fs_v)
        self.adc_bits = int(adc_bits)
        self.lsb_v = self.adc_fs_v / float(1 << (self.adc_bits - 1))
        self.started = (started or datetime.now(UTC)).astimezone(UTC)
        self.rows_written = 0
        self.status: str | None = None
        self._t0 = time.monotonic()
        base = Path(folder) if folder is not None else default_records_dir()
        self._fh: IO[str] | None = None
        self.path = self._open_unique(base, prefix)
        header: dict[str, Any] = {
            "source": self.source,
            "cpr": self.cpr,
            "adc_fs_v": self.adc_fs_v,
            "adc_bits": self.adc_bits,
            "started_utc": self.started.strftime("%Y-%m-%dT%H:%M:%S.%fZ"),
        }
        for key, value in (meta or {}).items():
            if key not in header:
                header[key] = value
        lines = [FORMAT_LINE]
        lines += [f"# {self._key(k)}={_meta_value(v)}" for k, v in header.items()]
        lines.append(",".join(COLUMNS))
        self._emit("\n".join(lines) + "\n")

    @staticmethod
    def _key(key: str) -> str:
        if not _KEY_RE.match(str(key)):
            raise ValueError(f"bad records metadata key {key!r}")
        return str(key)

    def _open_unique(self, base: Path, prefix: str) -> Path:
        stamp = self.started.strftime("%Y%m%d-%H%M%S")
        tag = re.sub(r"[^A-Za-z0-9_\-]+", "_", self.source) or "seek"
        try:
            base.mkdir(parents=True, exist_ok=True)
            for k in range(1, 10_000):
                suffix = "" if k == 1 else f"-{k}"
                path = base / f"{prefix}-{stamp}-{tag}{suffix}.csv"
                try:
                    self._fh = open(path, "x", encoding="utf-8", newline="")  # noqa: SIM115
                except FileExistsError:
                    continue
                return path
        except OSError as exc:
            why = exc.strerror or str(exc)
            raise InputError(f"cannot create a records file in {base}: {why}") from None
        raise InputError(f"cannot create a records file in {base}: too many files named {stamp}")

    def _emit(self, text: str) -> None:
        if self._fh is None:
            raise ValueError(f"records file {self.path} is already finished")
        self._fh.write(text)
        self._fh.flush()

    def elapsed_s(self) -> float:
        """Seconds since the writer was opened (the default t_s of a record)."""
        return time.monotonic() - self._t0

    def write(
        self,
        index: int,
        encoder: int,
        n: int,
        sum_y: int,
        sum_y2: int,
        flags: int = 0,
        t_s: float | None = None,
        *,
        spread: int | None = None,
        y_min: int | None = None,
        y_max: int | None = None,
        saturated: int | None = None,
        out_of_range: int | None = None,
        tstamp: int | None = None,
        residual: int | None = None,
    ) -> None:
        """Append one position's record and flush it to disk.

        index: position index; encoder: count at the window; n, sum_y, sum_y2: the window's
        sample count, sum and sum of squares (ADC LSBs); flags: the record's flag bits;
        t_s: seconds since the start of the seek (default: time since the writer opened);
        spread: encoder count spread over the window; y_min, y_max: extreme samples (LSBs);
        saturated, out_of_range: flagged sample counts; tstamp: the window's first sample
        number; residual: the core's residual sum S 2^FO - N y(theta) against its loaded BP
        network (ADC LSB with FO fraction bits). Fields not given are left empty.
        """
        n = int(n)
        sum_y = int(sum_y)
        gyro_v = sum_y / n * self.lsb_v if n > 0 else math.nan
        t = self.elapsed_s() if t_s is None else float(t_s)
        row = (
            str(int(index)),
            str(int(encoder)),
            _fmt_float(gyro_v),
            _fmt_float(t),
            str(n),
            str(sum_y),
            str(int(sum_y2)),
            str(int(flags)),
            *("" if v is None else str(int(v))
              for v in (spread, y_min, y_max, saturated, out_of_range, tstamp, residual)),
        )
        self._emit(",".join(row) + "\n")
        self.rows_written += 1

    def finish(self, status: str = "complete", **meta: Any) -> None:
        """Append any final ``# key=value`` metadata, then ``# status=<status>``, and close.

        status: ``complete`` or ``incomplete: <reason>``. A second call does nothing.
        """
        if self._fh is None:
            return
        lines = [f"# {self._key(k)}={_meta_value(v)}" for k, v in meta.items()]
        lines.append(f"# status={_meta_value(status)}")
        self._emit("\n".join(lines) + "\n")
        self.status = _meta_value(status)
        self.close()

    def close(self) -> None:
        """Close the file without a status line (prefer :meth:`finish`)."""
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def __enter__(self) -> RecordWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._fh is None:
            return
        if exc_type is None:
            self.finish("complete")
        elif issubclass(exc_type, KeyboardInterrupt):
            self.finish("incomplete: interrupted")
        else:
            reason = str(exc) or exc_type.__name__
            self.finish(f"incomplete: {reason}")


@dataclass
class Records:
    """Per-position records read back from a CSV file."""

    path: Path
    encoder: np.ndarray
    gyro_v: np.ndarray
    t_s: np.ndarray | None
    cpr: int
    meta: dict[str, str] = field(default_factory=dict)
    nsfpga_format: bool = False

    @property
    def theta_rad(self) -> np.ndarray:
        """Position angles in radians: 2 pi * encoder / cpr."""
        return 2.0 * np.pi * self.encoder.astype(np.float64) / float(self.cpr)

    @property
    def status(self) -> str | None:
        """The file's final status line, if any."""
        return self.meta.get("status")

    @property
    def complete(self) -> bool:
        """False when the seek said it was incomplete, or an nsfpga file has no status line."""
        if self.status is not None:
            return self.status.strip() == "complete"
        return not self.nsfpga_format

    def __len__(self) -> int:
        return int(self.encoder.size)


def _parse_cpr(value: Any, where: str) -> int:
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: cpr {value!r} is not a number") from None
    if not math.isfinite(f) or not f.is_integer():
        raise InputError(f"{where}: cpr {value!r} is not an integer")
    if f <= 0:
        raise InputError(f"{where}: cpr must be a positive number of counts, got {value!r}")
    return int(f)


@dataclass
class _Table:
    """A records CSV split into metadata, header and data rows."""

    path: Path
    name: str
    meta: dict[str, str]
    nsfpga_format: bool
    header: list[str] | None
    rows: list[tuple[int, list[str]]]


def _read_table(path: str | Path) -> _Table:
    """Read and split a records CSV; every problem is an InputError naming the file."""
    p = Path(path)
    name = str(path)
    try:
        with open(p, encoding="utf-8-sig", newline="") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise InputError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{name}: is a directory, not a records file") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: not a text (UTF-8) file: {exc.reason}") from None
    except OSError as exc:
        raise InputError(f"{name}: cannot read: {exc.strerror or exc}") from None
    if not text.strip():
        raise InputError(f"{name}: the file is empty")

    meta: dict[str, str] = {}
    nsfpga_format = False
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    try:
        for lineno, fields in _csv_lines(text):
            if header is None:
                header = [h.strip().lower() for h in fields]
            else:
                rows.append((lineno, fields))
    except csv.Error as exc:
        raise InputError(f"{name}: not a valid CSV file: {exc}") from None
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped.startswith("#"):
            continue
        body = stripped[1:].strip()
        if body == FORMAT_LINE[1:].strip():
            nsfpga_format = True
        key, sep, value = body.partition("=")
        if sep and _KEY_RE.match(key.strip()):
            meta[key.strip()] = value.strip()
    return _Table(p, name, meta, nsfpga_format, header, rows)


def read_records(path: str | Path, cpr: int | None = None) -> Records:
    """Read a records CSV (a seek's, or any CSV with ``encoder`` and ``gyro_v`` columns).

    Lines starting with ``#`` are comments; ``# key=value`` ones are metadata. The first
    other non-blank line is the header; columns besides encoder, gyro_v and t_s are ignored.
    cpr: this argument, else the file's ``cpr`` metadata, else 460800.
    Every problem is an InputError naming the file and the line/column.
    """
    table = _read_table(path)
    p, name, meta, nsfpga_format = table.path, table.name, table.meta, table.nsfpga_format
    header, rows = table.header, table.rows

    if header is None:
        raise InputError(f"{name}: no header row (the file holds only comments)")
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        names = ", ".join(repr(c) for c in missing)
        raise InputError(
            f"{name}: missing column(s) {names} in the header row "
            f"(found: {', '.join(repr(h) for h in header)})"
        )
    if cpr is not None:
        cpr_v = _parse_cpr(cpr, f"{name}")
    elif "cpr" in meta:
        cpr_v = _parse_cpr(meta["cpr"], f"{name}: metadata")
    else:
        cpr_v = DEFAULT_CPR

    if len(rows) < 4:
        raise InputError(
            f"{name}: {len(rows)} data row(s); at least 4 positions are needed for a fit"
        )
    i_enc = header.index("encoder")
    i_gyro = header.index("gyro_v")
    i_t = header.index("t_s") if "t_s" in header else None

    encoder = np.empty(len(rows), dtype=np.int64)
    gyro = np.empty(len(rows), dtype=np.float64)
    t_s = np.empty(len(rows), dtype=np.float64) if i_t is not None else None
    for k, (lineno, fields) in enumerate(rows):
        where = f"{name} line {lineno} (data row {k + 1})"
        enc_f = _number(fields, i_enc, "encoder", where)
        if not enc_f.is_integer():
            raise InputError(f"{where}, column 'encoder': {enc_f!r} is not a whole count")
        if not 0 <= enc_f < cpr_v:
            raise InputError(
                f"{where}, column 'encoder': {int(enc_f)} is outside 0..{cpr_v - 1} (cpr = {cpr_v})"
            )
        encoder[k] = int(enc_f)
        gyro[k] = _number(fields, i_gyro, "gyro_v", where)
        if t_s is not None and i_t is not None:
            t_s[k] = _number(fields, i_t, "t_s", where)
    if np.all(encoder == encoder[0]):
        raise InputError(
            f"{name}: all {len(rows)} positions have the same encoder value {int(encoder[0])}; "
            "the heading needs positions around the circle"
        )
    return Records(
        path=p,
        encoder=encoder,
        gyro_v=gyro,
        t_s=t_s,
        cpr=cpr_v,
        meta=meta,
        nsfpga_format=nsfpga_format,
    )


def _csv_lines(text: str) -> Iterator[tuple[int, list[str]]]:
    """(line number, fields) of every non-comment, non-blank line, each parsed on its own."""
    for i, line in enumerate(text.splitlines()):
        if line.strip() and not line.lstrip().startswith("#"):
            yield i + 1, next(csv.reader([line]))


def _number(fields: list[str], index: int, column: str, where: str) -> float:
    """The finite float in fields[index], or an InputError naming the row and column."""
    if index >= len(fields) or not fields[index].strip():
        raise InputError(f"{where}, column {column!r}: no value")
    raw = fields[index].strip()
    try:
        value = float(raw)
    except ValueError:
        raise InputError(f"{where}, column {column!r}: {raw!r} is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{where}, column {column!r}: {raw!r} is not a finite number")
    return value


@dataclass(frozen=True)
class Windows:
    """One file's windows as the FPGA sees them: counts and integer window sums."""

    counts: np.ndarray
    sums: list[int]
    source: str  # "sum_y" or "round(gyro_v / lsb * n)"


def _header_and_rows(records: Records) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and data rows of the records file, as :func:`read_records` splits them."""
    try:
        text = records.path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{records.path}: cannot read: {exc}") from None
    lines = list(_csv_lines(text))
    header = [h.strip().lower() for h in lines[0][1]]
    return header, lines[1:]


def _whole(fields: list[str], index: int, column: str, where: str) -> int:
    """The integer in fields[index] (exact for big values), or an InputError."""
    raw = fields[index].strip() if index < len(fields) else ""
    try:
        return int(raw)
    except ValueError:
        pass
    value = _number(fields, index, column, where)
    if not value.is_integer():
        raise InputError(f"{where}, column {column!r}: {raw!r} is not a whole number")
    return int(value)


def meta_positive(meta: dict[str, str], key: str, where: object) -> float | None:
    """A finite positive metadata number, None when absent; InputError when malformed."""
    raw = meta.get(key)
    if raw is None:
        return None
    try:
        value = float(raw)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"{where}: metadata {key}={raw!r} is not a positive number")
    return value


def _meta_number(records: Records, key: str, default: float) -> float:
    value = meta_positive(records.meta, key, records.path)
    return default if value is None else value


def read_windows(records: Records) -> Windows:
    """The integer window sums of a records file (``sum_y``, else made from ``gyro_v``)."""
    header, rows = _header_and_rows(records)
    if len(rows) != len(records):
        raise InputError(f"{records.path}: the file changed while it was read")
    name = str(records.path)
    if "sum_y" in header:
        i = header.index("sum_y")
        sums = [_whole(f, i, "sum_y", f"{name} line {ln} (data row {k + 1})")
                for k, (ln, f) in enumerate(rows)]
        return Windows(records.encoder.copy(), sums, "sum_y")
    fs_v = _meta_number(records, "adc_fs_v", DEFAULT_ADC_FS_V)
    bits = _meta_number(records, "adc_bits", float(DEFAULT_ADC_BITS))
    if not bits.is_integer() or bits < 2:
        raise InputError(f"{name}: metadata adc_bits={records.meta['adc_bits']!r} is not an "
                         "integer >= 2")
    lsb = fs_v / 2.0 ** (int(bits) - 1)
    if "n" in header:
        i = header.index("n")
        ns = [_whole(f, i, "n", f"{name} line {ln} (data row {k + 1})")
              for k, (ln, f) in enumerate(rows)]
        bad = [k for k, v in enumerate(ns) if v < 1]
        if bad:
            raise InputError(f"{name} data row {bad[0] + 1}, column 'n': {ns[bad[0]]} samples; "
                             "a window needs at least 1")
    else:
        ns = [1] * len(rows)
    sums = [round(float(v) / lsb * n) for v, n in zip(records.gyro_v, ns, strict=True)]
    return Windows(records.encoder.copy(), sums, "round(gyro_v / lsb * n)")


@dataclass
class StaticRecording:
    """The windows of a static recording (``nsfpga record``): the table held still, windows
    back to back. gyro_v is each window's mean (volts); tstamp and n, where the file has
    them, prove that the windows are back to back."""

    path: Path
    gyro_v: np.ndarray
    n: np.ndarray | None
    tstamp: np.ndarray | None
    flags: np.ndarray | None
    meta: dict[str, str] = field(default_factory=dict)

    @property
    def status(self) -> str | None:
        return self.meta.get("status")

    def meta_float(self, key: str) -> float | None:
        """A finite positive metadata number, None when absent; InputError when malformed."""
        return meta_positive(self.meta, key, self.path)

    def gaps(self) -> list[int]:
        """Rows k whose window does not start where window k - 1 ended (a lost or repeated
        sample span), from tstamp and n; [] when the file has no tstamp/n columns."""
        if self.tstamp is None or self.n is None or self.tstamp.size < 2:
            return []
        expect = self.tstamp[:-1] + self.n[:-1]
        return [int(k) + 1 for k in np.nonzero(self.tstamp[1:] != expect)[0]]


def read_static(path: str | Path) -> StaticRecording:
    """Read a static recording's CSV: the column gyro_v (window means, volts), and n,
    tstamp, flags where present; any CSV with a gyro_v column works."""
    table = _read_table(path)
    name = table.name
    if table.header is None:
        raise InputError(f"{name}: no header row (the file holds only comments)")
    header, rows = table.header, table.rows
    if "gyro_v" not in header:
        raise InputError(f"{name}: no 'gyro_v' column in the header row")
    if not rows:
        raise InputError(f"{name}: no data rows")
    i_gyro = header.index("gyro_v")
    gyro = np.empty(len(rows), dtype=np.float64)
    ints = {c: np.empty(len(rows), dtype=np.int64) for c in ("n", "tstamp", "flags")
            if c in header}
    for k, (lineno, fields) in enumerate(rows):
        where = f"{name} line {lineno} (data row {k + 1})"
        gyro[k] = _number(fields, i_gyro, "gyro_v", where)
        for col, arr in ints.items():
            value = _number(fields, header.index(col), col, where)
            if not value.is_integer() or value < 0:
                raise InputError(f"{where}, column {col!r}: {value!r} is not a count")
            arr[k] = int(value)
    return StaticRecording(table.path, gyro, ints.get("n"), ints.get("tstamp"),
                           ints.get("flags"), table.meta)
