"""Calibrating a batch: every frame of a chunk in order, tracked within each clip or folder of
frames, and the one run loop (:func:`run_batch`) that feeds every output, here or in parallel.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import suppress
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..courts.loader import load_court
from ..courts.model import Court
from ..frames.cold import calibrate_image
from ..frames.result import FrameRecord, FrameResult
from ..frames.tracking import Tracker
from ..outputs.debug_sheet import debug_sheet_jpeg
from ..register.model import ModelLines, model_lines
from .plan import Chunk, plan_chunks
from .sources import Frame, read_frames

if TYPE_CHECKING:  # it runs the chunks given here
    from .parallel import ParallelRunner


def iter_chunk(chunk: Chunk, court: Court, *, model: ModelLines | None = None,
               principal_point: np.ndarray | None = None, track: bool = True,
               fix_position: bool = True, keep_debug: bool = False,
               ) -> Iterator[tuple[Frame, FrameResult | None]]:
    """The frames of a chunk not in ``chunk.skip``, each with its calibration (None for an input
    that could not be read: ``frame.error`` says why). Tracking (``track``) starts cold at the
    chunk's first frame."""
    model = model or model_lines(court)
    tracker = Tracker(court, principal_point, fix_position, model) if track else None
    for source, file in zip(chunk.sources, chunk.files):
        frames = read_frames(file, chunk.start if chunk.video else 0)
        try:
            for frame in frames:
                if chunk.stop is not None and frame.index >= chunk.stop:
                    break
                frame = replace(frame, source=source)
                wanted = (source, frame.index) not in chunk.skip
                if frame.image is None:
                    if wanted:
                        yield frame, None
                    continue
                if tracker is not None:
                    result = tracker.step(frame.image)
                elif wanted:
                    result = calibrate_image(frame.image, court, principal_point, model=model,
                                             keep_debug=keep_debug)
                if wanted:
                    yield frame, result
        finally:
            frames.close()


def calibrate_inputs(inputs: str | Path | Sequence[str | Path], court: Court | str | Path, *,
                     principal_point: np.ndarray | None = None, track: bool = True,
                     fix_position: bool = True, done: frozenset[tuple[str, int]] = frozenset(),
                     keep_debug: bool = False, chunk_frames: int | None = None,
                     ) -> Iterator[tuple[Frame, FrameResult | None]]:
    """Every frame of the inputs with its calibration (None for an input that could not be
    read: ``frame.error`` says why), in order, as ``fivepoint calibrate`` does them::

        for frame, result in calibrate_inputs("match.mp4", "soccer"):
            print(frame.index, result.status, result.camera)

    ``inputs`` is one or more image files, folders of images, globs or videos; ``court`` a
    :class:`Court` or a court name or YAML path. Within a clip or folder of frames the
    frames are tracked (``track``; ``fix_position``: once a shot's frames agree on the
    camera's position). Frames listed in ``done`` (source, index) are skipped, exactly those
    (see :func:`plan_chunks`). With ``chunk_frames``, tracking restarts every that many
    frames, as in a parallel run with the same chunks (which then gives the same rows)."""
    inputs = [str(inputs)] if isinstance(inputs, (str, Path)) else [str(i) for i in inputs]
    if not isinstance(court, Court):
        court = load_court(court)
    model = model_lines(court)
    for chunk in plan_chunks(inputs, chunk_frames, done):
        yield from iter_chunk(chunk, court, model=model, principal_point=principal_point,
                              track=track, fix_position=fix_position, keep_debug=keep_debug)


@dataclass(frozen=True)
class RunOptions:
    """How a run calibrates: ``principal_point`` (px, default each frame's centre), ``track``
    within each clip or folder of frames, ``fix_position`` once a shot's frames agree on it,
    and ``debug``: every frame cold, its debug sheet in its record."""

    principal_point: np.ndarray | None = None
    track: bool = True
    fix_position: bool = True
    debug: bool = False


def chunk_records(chunk: Chunk, court: Court, options: RunOptions = RunOptions(), *,
                  model: ModelLines | None = None,
                  ) -> Iterator[tuple[FrameRecord, np.ndarray | None]]:
    """The records of a chunk's frames in order, each with its frame's image (None for an
    input that gave none)."""
    for frame, result in iter_chunk(chunk, court, model=model,
                                    principal_point=options.principal_point,
                                    track=options.track and not options.debug,
                                    fix_position=options.fix_position, keep_debug=options.debug):
        record = FrameRecord.of(frame, result)
        if options.debug and result is not None:
            record.debug_sheet = debug_sheet_jpeg(frame.image, result, court)
        yield record, frame.image


def run_chunk(chunk: Chunk, court: Court | str, options: RunOptions = RunOptions(),
              ) -> list[FrameRecord]:
    """Calibrate one chunk (in a worker process): its frames' records, in order. ``court`` is a
    Court (it pickles) or a court name / YAML path."""
    if isinstance(court, str):
        court = load_court(court)
    return [record for record, _ in chunk_records(chunk, court, options)]


class FrameSink(Protocol):
    """An output of a run (the CSV, the recording, the debug sheets, a progress display): it
    gets every record in plan order, with the frame's image when the run has it."""

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None: ...


class ChunkFailed(Protocol):
    """What to do when a chunk's calibration raised (its frames stay undone: a resumed run
    does them): ``(chunk, message)``."""

    def __call__(self, chunk: Chunk, message: str) -> None: ...


def error_message(exc: BaseException) -> str:
    """An exception as the one-line message a failed chunk reports."""
    return f"{type(exc).__name__}: {exc}"


def run_batch(chunks: list[Chunk], court: Court, sinks: Sequence[FrameSink], *,
              options: RunOptions = RunOptions(), runner: ParallelRunner | None = None,
              on_failure: ChunkFailed | None = None) -> int:
    """Calibrate the chunks and write every frame's record to every sink, in plan order;
    returns how many chunks failed (each reported to ``on_failure`` as it fails, the others go
    on).

    Without ``runner`` the chunks are calibrated here, one after the other, and the sinks get
    each frame's image too; with one (:class:`~fivepoint_sports.batch.parallel.ParallelRunner`,
    local processes or a Dask cluster) they finish in any order and their records are held
    until those before them are written. Should the run stop (an interrupt, a worker lost, a
    sink that cannot write), the records held are written before the error goes on: nothing
    calibrated is lost.
    """
    def write(record: FrameRecord, image: np.ndarray | None) -> None:
        for sink in sinks:
            sink.write(record, image)

    def failed(chunk: Chunk, message: str) -> None:
        if on_failure is not None:
            on_failure(chunk, message)

    failures = 0
    if runner is None:
        model = model_lines(court)
        for chunk in chunks:
            records = chunk_records(chunk, court, options, model=model)
            while True:
                try:
                    record, image = next(records)
                except StopIteration:
                    break
                except Exception as exc:  # the chunk's calibration, not a sink: go on
                    failures += 1
                    failed(chunk, error_message(exc))
                    break
                write(record, image)
        return failures
    in_order = InOrder()
    try:
        for outcome in runner.run(chunks, court, options):
            if outcome.error is not None:
                failures += 1
                failed(outcome.chunk, outcome.error)
            for record in in_order.add(outcome.position, outcome.records):
                write(record, None)
    except BaseException:
        with suppress(Exception):  # the error that stopped the run is the one to report
            for record in in_order.rest():
                write(record, None)
        raise
    return failures


class InOrder:
    """Releases the chunks' records in plan order as they arrive in any order."""

    def __init__(self) -> None:
        self._next = 0
        self._held: dict[int, list[FrameRecord]] = {}

    def add(self, position: int, records: list[FrameRecord]) -> list[FrameRecord]:
        """The records of the chunk at ``position`` in the plan, and those held for it: the
        ones that may go out now."""
        self._held[position] = records
        out: list[FrameRecord] = []
        while self._next in self._held:
            out.extend(self._held.pop(self._next))
            self._next += 1
        return out

    def rest(self) -> list[FrameRecord]:
        """The records still held (chunks done after one that is not), in plan order: for a
        run that stops."""
        out = [record for position in sorted(self._held) for record in self._held[position]]
        self._held.clear()
        return out
