"""The per-frame camera CSV of CONVENTIONS.md, which this module owns column by column: the fixed
columns (:data:`CSV_COLUMNS`), those a calibration run writes after them (:data:`RUN_COLUMNS`),
the writer (flushed per row), the run's sink (:class:`CsvSink`), the reader and what a resumed
run skips (:func:`done_frames`)."""

from __future__ import annotations

import csv
import math
import os
import re
import shutil
import time
from collections.abc import Iterable, Mapping
from itertools import accumulate
from pathlib import Path
from types import TracebackType
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from ..camera import Camera
from ..frames.result import CAMERA_STATUSES, TRACKED_METHODS
from ..solve.covariance import STD_NAMES

if TYPE_CHECKING:  # a record is only read here
    from ..frames.result import FrameRecord

#: the fixed columns, in this order; more may follow
CSV_COLUMNS = (
    "source", "frame", "time_s", "status", "focal_px", "cx", "cy", "cam_x", "cam_y", "cam_z",
    "pan_deg", "tilt_deg", "roll_deg", "reproj_rms_px", "n_points",
    "h11", "h12", "h13", "h21", "h22", "h23", "h31", "h32", "h33",
)

#: the ``status`` of an input that gave no frame (``batch.sources.read_frames`` says which; a
#: resumed run tries it again)
INPUT_ERRORS = ("missing", "unreadable", "no_images", "too_large")
#: the columns of the standard deviations (``FrameRecord.std``): focal (px), centre (m), pan,
#: tilt and roll (deg)
STD_COLUMNS = tuple(f"std_{name}" for name in STD_NAMES)
#: the lens' columns (CONVENTIONS.md's radial distortion; 0 and 0 for a pinhole)
LENS_COLUMNS = ("k1", "k2")
#: the columns a calibration run writes after :data:`CSV_COLUMNS`, in CONVENTIONS.md's order
RUN_COLUMNS = ("method", "matched_fraction", "time_ms", *STD_COLUMNS, "width", "height",
               *LENS_COLUMNS, "std_k1", "confidence")


def _fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, (float, np.floating)):
        return "" if not math.isfinite(value) else repr(float(value))
    return str(value)


def camera_fields(camera: Camera) -> dict[str, float]:
    """The numeric CSV fields of a camera (its lens' ``k1``, ``k2`` too, for a writer with those
    columns); the homography (to undistorted pixels) is normalised to h33 = 1 where it can be
    (else to unit norm), signed so that visible ground points have w > 0."""
    pan, tilt, roll = camera.angles_deg
    H = camera.homography
    if abs(H[2, 2]) > 1e-12 and H[2, 2] > 0:
        H = H / H[2, 2]
    fields = {"focal_px": camera.focal_px, "cx": camera.principal_point[0],
              "cy": camera.principal_point[1], "cam_x": camera.centre[0],
              "cam_y": camera.centre[1], "cam_z": camera.centre[2], "pan_deg": pan,
              "tilt_deg": tilt, "roll_deg": roll, "k1": camera.k1, "k2": camera.k2}
    fields.update({f"h{r + 1}{c + 1}": H[r, c] for r in range(3) for c in range(3)})
    return fields


def camera_from_row(row: Mapping[str, str]) -> Camera | None:
    """The camera of a CSV row (None where ``status`` is not ``ok``: an ``uncertain`` row's
    camera is not one to map with), with its lens where the row has ``k1``, ``k2`` (a pinhole
    where not)."""
    if row.get("status") != "ok":
        return None
    f = float(row["focal_px"])
    camera = Camera.from_angles(float(row["pan_deg"]), float(row["tilt_deg"]),
                                float(row["roll_deg"]),
                                [float(row["cam_x"]), float(row["cam_y"]), float(row["cam_z"])],
                                f, [float(row["cx"]), float(row["cy"])])
    k1, k2 = (float(row.get(k) or 0.0) for k in LENS_COLUMNS)
    return camera if k1 == 0.0 and k2 == 0.0 else camera.with_lens(k1, k2)


class CameraCsvWriter:
    """Write one row per frame, flushed to the operating system as each row is done, so that
    an interrupted or killed run leaves a valid CSV of every frame written (and synced to disk
    at least once a second and on closing, against a machine going down).

    Use as a context manager::

        with CameraCsvWriter("cameras.csv", extra_columns=["method"]) as out:
            out.write(source="clip.mp4", frame=0, time_s=0.0, camera=cam, n_points=9,
                      reproj_rms_px=0.4, method="five_point")
            out.write(source="bad.jpg", frame=0, status="unreadable")
    """

    def __init__(self, path: str | Path, extra_columns: Iterable[str] = (),
                 append: bool = False) -> None:
        self.path = Path(path)
        self.columns = list(CSV_COLUMNS) + [c for c in extra_columns if c not in CSV_COLUMNS]
        self._append = append and self.path.exists() and self.path.stat().st_size > 0
        self._file: IO[str] | None = None
        self._writer: Any = None
        self._synced = 0.0
        self._spans: list[tuple[tuple[str, int], int, int]] = []  # this session's rows

    def __enter__(self) -> CameraCsvWriter:
        if self._append:
            header = _header(self.path)  # judged before the file is touched
            if header is None:  # killed while writing our header: start the file afresh
                self._append = False
            else:
                _drop_partial_last_line(self.path)
                self.columns = header  # go on with the file's own columns
        self._file = open(self.path, "a" if self._append else "w", newline="")  # noqa: SIM115
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, extrasaction="ignore")
        if not self._append:
            self._writer.writeheader()
            self._flush()
        return self

    def write(self, *, source: str, frame: int, time_s: float | None = None,
              status: str = "ok", camera: Camera | None = None, **extra: Any) -> None:
        """One row; ``camera`` fills the numeric fields when ``status`` is ``ok`` or
        ``uncertain`` (:data:`.CAMERA_STATUSES`)."""
        if self._writer is None:
            raise RuntimeError("use CameraCsvWriter as a context manager")
        row: dict[str, Any] = {"source": source, "frame": frame, "time_s": time_s,
                               "status": status}
        if status in CAMERA_STATUSES and camera is not None:
            row.update(camera_fields(camera))
        else:
            extra = {k: v for k, v in extra.items() if k not in CSV_COLUMNS}
        row.update(extra)
        start = self._file.tell()  # type: ignore[union-attr]
        self._writer.writerow({k: _fmt(v) for k, v in row.items()})
        self._flush()
        self._spans.append(((source, int(frame)), start, self._file.tell()))  # type: ignore

    def put_in_order(self, keys: Iterable[tuple[str, int]]) -> None:
        """Rewrite the rows written since the file was opened in the order of ``keys``
        (source, frame): rows written as they were done, in any order, take a run's order at
        its end (rows not listed follow, as they were). The file is replaced whole (a copy
        written, synced, renamed over it): killed meanwhile, it holds every row, in one order
        or the other."""
        if self._file is None or len(self._spans) < 2:
            return
        rank = {key: k for k, key in enumerate(keys)}
        order = sorted(range(len(self._spans)),
                       key=lambda i: (rank.get(self._spans[i][0], len(rank)), i))
        if order == sorted(order):
            return
        self._flush(sync=True)
        data = self.path.read_bytes()
        first = self._spans[0][1]
        rows = [data[self._spans[i][1]:self._spans[i][2]] for i in order]
        tmp = self.path.with_name(f".{self.path.name}.reordered")
        with open(tmp, "wb") as fh:
            fh.write(data[:first])
            fh.write(b"".join(rows))
            fh.write(data[self._spans[-1][2]:])
            fh.flush()
            os.fsync(fh.fileno())
        self._file.close()
        os.replace(tmp, self.path)
        self._file = open(self.path, "a", newline="")  # noqa: SIM115
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, extrasaction="ignore")
        ends = list(accumulate((len(r) for r in rows), initial=first))
        self._spans = [(self._spans[i][0], a, b) for i, a, b in zip(order, ends, ends[1:])]

    def _flush(self, sync: bool = False) -> None:
        assert self._file is not None
        self._file.flush()
        now = time.monotonic()
        if sync or now - self._synced >= 1.0:
            os.fsync(self._file.fileno())
            self._synced = now

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self._file is not None:
            self._flush(sync=True)
            self._file.close()
            self._file = None


def _drop_partial_last_line(path: Path) -> None:
    """A run killed while writing may leave half a row: cut it, so that appending goes on from
    the last whole one."""
    with open(path, "rb+") as fh:
        data = fh.read()
        if data and not data.endswith(b"\n"):
            fh.truncate(data.rfind(b"\n") + 1)


def _header(path: Path) -> list[str] | None:
    """The columns of a camera CSV to append to, or None where its header line was cut short
    (a run killed while writing it); a ValueError for any other file."""
    with open(path, "rb") as fh:
        first = fh.readline()
    try:
        text = first.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a camera CSV (not UTF-8 text)") from None
    if not text.endswith("\n"):
        if ",".join(CSV_COLUMNS).startswith(text):
            return None
        raise ValueError(f"{path}: not a camera CSV: its first line is cut short")
    header = next(csv.reader([text]), [])
    missing = missing_columns(header)
    if missing:
        raise ValueError(f"{path}: {missing}")
    return header


def missing_columns(header: Iterable[str]) -> str:
    """Why ``header`` is not a camera CSV's (the CONVENTIONS.md columns it lacks), or ``""``."""
    have = set(header)
    missing = [c for c in CSV_COLUMNS if c not in have]
    if not missing:
        return ""
    return ("not a camera CSV: its header has no " + ", ".join(missing[:4])
            + (f" (and {len(missing) - 4} more)" if len(missing) > 4 else ""))


def read_camera_csv(path: str | Path) -> list[dict[str, str]]:
    """All rows of a camera CSV as dicts of strings (none for an empty file); a ValueError
    naming the file if it is not one: a header without one of :data:`CSV_COLUMNS`, bytes that
    are not UTF-8, a field the csv module refuses."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.DictReader(fh)
            missing = "" if reader.fieldnames is None else missing_columns(reader.fieldnames)
            if missing:
                raise ValueError(missing)
            return list(reader)
    except (ValueError, csv.Error) as exc:  # UnicodeDecodeError is a ValueError
        raise ValueError(f"{path}: {exc}") from None


def record_fields(record: FrameRecord) -> dict[str, Any]:
    """A calibration run's row of a frame: the keyword arguments of
    :meth:`CameraCsvWriter.write` (:data:`RUN_COLUMNS` after the fixed ones)."""
    if record.error:
        return {"source": record.source, "frame": record.frame, "status": record.error}
    return {"source": record.source, "frame": record.frame, "time_s": record.time_s,
            "status": record.status, "camera": record.camera,
            "reproj_rms_px": record.reproj_rms_px, "n_points": record.n_points,
            "method": record.method, "matched_fraction": record.matched_fraction,
            "time_ms": record.time_ms, **{f"std_{k}": v for k, v in record.std.items()},
            **image_size_fields(record.image_size), "confidence": record.confidence}


def image_size_fields(size: tuple[int, int] | None) -> dict[str, int]:
    """The ``width`` and ``height`` columns of a frame of ``size`` (none where unknown)."""
    return {} if size is None else {"width": int(size[0]), "height": int(size[1])}


class CsvSink:
    """The camera CSV of a calibration run, as a sink of its records: one row per
    :class:`~fivepoint_sports.frames.result.FrameRecord`, flushed as it is written
    (:class:`CameraCsvWriter`). With ``append``, an existing camera CSV goes on with its own
    columns (:attr:`missing` names the run's that an older version's file lacks)."""

    def __init__(self, path: str | Path, append: bool = False) -> None:
        self._writer = CameraCsvWriter(path, extra_columns=RUN_COLUMNS, append=append)

    def __enter__(self) -> CsvSink:
        self._writer.__enter__()
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self._writer.__exit__(exc_type, exc, tb)

    @property
    def missing(self) -> list[str]:
        """The run's columns the file has not (an older version's file appended to)."""
        return [c for c in RUN_COLUMNS if c not in self._writer.columns]

    #: a parallel run's records are written as they are done, in any order (nothing is held
    #: back from the file), and put in plan order at the run's end
    streams = True

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        self._writer.write(**record_fields(record))

    def put_in_plan_order(self, keys: list[tuple[str, int]]) -> None:
        self._writer.put_in_order(keys)


def is_done(row: Mapping[str, str | None]) -> bool:
    """Whether a resumed run may skip the frame of a camera CSV row: a whole row (one cut short
    by a killed run has no last field) of a frame that was read. A row of an input that was
    missing or unreadable is tried again, and the new row follows it."""
    return (re.fullmatch(r"[0-9]+", row.get("frame") or "") is not None
            and list(row.values())[-1] is not None and row.get("status") not in INPUT_ERRORS)


def done_frames(path: str | Path) -> frozenset[tuple[str, int]]:
    """The (source, frame) pairs of a camera CSV that a resumed run skips (:func:`is_done`);
    a ValueError naming the file if it is not a camera CSV, and a :class:`DamagedCsvError`
    naming the line of the first damaged row (:func:`damaged_rows`)."""
    rows = read_camera_csv(path)  # a file that is not a camera CSV is told so first
    damaged = damaged_rows(path)
    if damaged:
        line, why = damaged[0]
        raise DamagedCsvError(f"{path}: line {line}: {why} ({len(damaged)} damaged row(s); "
                              "--repair keeps the whole rows and a copy of the file)")
    return frozenset((r["source"], int(r["frame"])) for r in rows if is_done(r))


def shot_starts(path: str | Path) -> frozenset[tuple[str, int]] | None:
    """The (source, frame) of a camera CSV's whole rows whose frame the run's tracker did not
    carry from the frame before (a cold start: after a cut, a lost track, at a chunk's start;
    a resumed run replays a shot cut off from there); None for a file without the ``method``
    column (an older version's), which cannot tell."""
    rows = read_camera_csv(path)
    if rows and "method" not in rows[0]:
        return None
    return frozenset((r["source"], int(r["frame"])) for r in rows
                     if is_done(r) and r.get("method") is not None
                     and r["method"] not in TRACKED_METHODS)


class DamagedCsvError(ValueError):
    """A camera CSV with rows no run of ours writes (edited, or damaged on disk)."""


def damaged_rows(path: str | Path) -> list[tuple[int, str]]:
    """(line, why) of each row of a camera CSV that no run of ours writes: a field holding a
    line break (an unterminated quote swallows the lines after it), too many or too few fields,
    a frame that is not a whole number. The last row may be cut short (a killed run's): it is
    not damage, a resumed run redoes its frame."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if header is None:
                return []
            rows = []
            start = reader.line_num + 1
            for row in reader:
                rows.append((start, row, reader.line_num))
                start = reader.line_num + 1
    except (ValueError, csv.Error) as exc:
        raise ValueError(f"{path}: {exc}") from None
    damaged = []
    for k, (line, row, end) in enumerate(rows):
        last = k == len(rows) - 1
        frame = row[header.index("frame")] if "frame" in header and len(row) > header.index(
            "frame") else ""
        if end > line or any("\n" in f or "\r" in f for f in row):
            damaged.append((line, "a field runs over several lines (an unterminated quote?)"))
        elif len(row) > len(header):
            damaged.append((line, f"{len(row)} fields, the header has {len(header)}"))
        elif len(row) < len(header) and not last:
            damaged.append((line, f"{len(row)} fields, the header has {len(header)}"))
        elif not re.fullmatch(r"[0-9]+", frame) and not (last and len(row) < len(header)):
            damaged.append((line, f"frame {frame!r} is not a frame index"))
    return damaged


def repair_camera_csv(path: str | Path) -> tuple[Path, int]:
    """Keep the whole rows of a damaged camera CSV (:func:`damaged_rows` drops the others),
    the file as it was copied beside it first (``<name>.damaged``); returns the copy's path
    and how many rows were dropped."""
    path = Path(path)
    damaged = {line for line, _ in damaged_rows(path)}
    copy = path.with_name(path.name + ".damaged")
    shutil.copyfile(path, copy)
    with open(copy, newline="", encoding="utf-8-sig") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        kept = []
        start = reader.line_num + 1
        for row in reader:
            if start not in damaged:
                kept.append(row)
            start = reader.line_num + 1
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(kept)
    return copy, len(damaged)
