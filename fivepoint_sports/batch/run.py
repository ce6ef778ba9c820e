"""Calibrating a batch: every frame of a chunk in order, tracked within each clip or folder of
frames, and the one run loop (:func:`run_batch`) that feeds every output, here or in parallel.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import closing
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ..courts.loader import load_court
from ..courts.model import Court
from ..frames.cold import calibrate_image
from ..frames.confidence import MIN_CONFIDENCE
from ..frames.result import FrameRecord, FrameResult
from ..frames.tracking import Tracker, is_cut, shot_thumbnail
from ..outputs.debug_sheet import debug_sheet_jpeg
from ..register.model import ModelLines, model_lines
from .plan import Chunk, plan_chunks
from .sources import MAX_PIXELS, Frame, read_frames

if TYPE_CHECKING:  # it runs the chunks given here
    from .parallel import ParallelRunner


def chunk_results(chunk: Chunk, court: Court, *, model: ModelLines | None = None,
                  principal_point: np.ndarray | None = None, track: bool = True,
                  fix_position: bool = True, keep_debug: bool = False,
                  max_pixels: int = MAX_PIXELS, lens: bool = True, fps: float | None = None,
                  min_confidence: float = MIN_CONFIDENCE, check_court: bool = False,
                  ) -> Iterator[tuple[Frame, FrameResult | None]]:
    """The frames of a chunk not in ``chunk.skip``, each with its calibration (None for an input
    that could not be read, or is larger than ``max_pixels``: ``frame.error`` says why).
    Tracking (``track``) starts cold at the chunk's first frame; ``lens`` False: pinhole
    cameras (no k1 fitted). An image is the frame its position says (``chunk.indices``), at
    ``frame / fps`` seconds given ``fps``. A camera whose confidence is under
    ``min_confidence`` is ``uncertain``, and so is one that another sport's court fits more
    surely, with ``check_court`` (:func:`.calibrate_image`)."""
    model = model or model_lines(court)
    tracker = Tracker(court, principal_point, fix_position, model, lens,
                      min_confidence, check_court) if track else None
    frames = _chunk_frames(chunk, max_pixels, fps)
    chosen = between_cuts(frames, chunk.start, chunk.stop) if chunk.at_cuts else frames
    try:
        for frame in chosen:
            if chunk.video and chunk.stop is not None and frame.index >= chunk.stop \
                    and not chunk.at_cuts:
                break
            wanted = (frame.source, frame.index) not in chunk.skip
            if frame.image is None:
                if wanted:
                    yield frame, None
                continue
            if tracker is not None:
                result = tracker.step(frame.image)
            elif wanted:
                result = calibrate_image(frame.image, court, principal_point, model=model,
                                         lens=lens, keep_debug=keep_debug,
                                         min_confidence=min_confidence,
                                         check_court=check_court)
            if wanted:
                yield frame, result
    finally:
        frames.close()


def _chunk_frames(chunk: Chunk, max_pixels: int, fps: float | None) -> Iterator[Frame]:
    """A chunk's frames in order, named as given: a video's from its start (from the frame
    before, at cuts), or each image as the frame its position says, at ``frame / fps``
    seconds given ``fps``."""
    if chunk.video:
        start = chunk.start
        frames = read_frames(chunk.files[0], max(start - 1, 0) if chunk.at_cuts else start,
                             max_pixels)
        try:
            for frame in frames:
                yield replace(frame, source=chunk.sources[0])
        finally:
            frames.close()
        return
    indices = chunk.indices or (0,) * len(chunk.sources)
    for source, file, position in zip(chunk.sources, chunk.files, indices):
        frames = read_frames(file, 0, max_pixels)
        try:
            for frame in frames:
                yield replace(frame, source=source, index=position,
                              time_s=position / fps if fps else None)
        finally:
            frames.close()


def between_cuts(frames: Iterator[Frame], start: int, stop: int | None) -> Iterator[Frame]:
    """The frames of a video (``frames``, read from ``start - 1``) from its first shot cut at
    or after ``start`` (``start`` itself when 0) to before its first cut at or after ``stop``
    (the end when None), told by the tracker's own test (:func:`.is_cut` on
    :func:`.shot_thumbnail`): the frames a tracker calibrates exactly as it would the whole
    clip, since it starts afresh at a cut. Only the frames before the first cut and those
    from ``stop - 1`` on are looked at; a chunk without a cut reads no further than ``stop``."""
    previous, started = None, start == 0
    for frame in frames:
        looked_at = not started or (stop is not None and frame.index >= stop - 1)
        thumb = shot_thumbnail(frame.image) if looked_at and frame.image is not None else None
        cut = thumb is not None and is_cut(previous, thumb)
        previous = thumb
        if not started:
            if stop is not None and frame.index >= stop:
                return  # no cut within it: the chunk before runs on through its frames
            started = frame.index >= start and cut
            if not started:
                continue
        if stop is not None and frame.index >= stop and cut:
            return  # the next chunk's first frame (this one's first, when it has none)
        yield frame


def _named(inputs: str | Path | Sequence[str | Path], court: Court | str | Path
           ) -> tuple[list[str], Court]:
    """The inputs as a list of names and the court as a model (loaded from a name or path)."""
    names = [str(inputs)] if isinstance(inputs, (str, Path)) else [str(i) for i in inputs]
    return names, court if isinstance(court, Court) else load_court(court)


def calibrate_inputs(inputs: str | Path | Sequence[str | Path], court: Court | str | Path, *,
                     principal_point: np.ndarray | None = None, track: bool = True,
                     fix_position: bool = True, done: frozenset[tuple[str, int]] = frozenset(),
                     keep_debug: bool = False, chunk_frames: int | None = None,
                     lens: bool = True, fps: float | None = None,
                     min_confidence: float = MIN_CONFIDENCE,
                     ) -> Iterator[tuple[Frame, FrameResult | None]]:
    """Every frame of the inputs with its calibration (None for an input that could not be
    read: ``frame.error`` says why), in order, as ``fivepoint calibrate`` does them::

        for frame, result in calibrate_inputs("match.mp4", "soccer"):
            print(frame.index, result.status, result.camera)

    ``inputs`` is one or more image files, folders of images, globs or videos; ``court`` a
    :class:`.Court` or a court name or YAML path. Within a clip or folder of frames the
    frames are tracked (``track``; ``fix_position``: once a shot's frames agree on the
    camera's position). Frames listed in ``done`` (source, index) are skipped, exactly those
    (see :func:`.plan_chunks`). With ``chunk_frames``, tracking restarts every that many
    frames, as in a parallel run with the same chunks (which then gives the same rows);
    ``lens`` False gives pinhole cameras; a folder's images are at ``frame / fps`` seconds; a
    camera whose confidence is under ``min_confidence`` is ``uncertain``."""
    inputs, court = _named(inputs, court)
    model = model_lines(court)
    for chunk in plan_chunks(inputs, chunk_frames, done, at_cuts=track):
        yield from chunk_results(chunk, court, model=model, principal_point=principal_point,
                                 track=track, fix_position=fix_position, keep_debug=keep_debug,
                                 lens=lens, fps=fps, min_confidence=min_confidence)


@dataclass(frozen=True)
class RunOptions:
    """How a run calibrates: ``principal_point`` (px, default each frame's centre), ``track``
    within each clip or folder of frames, ``fix_position`` once a shot's frames agree on it,
    ``debug_sheets``: every frame calibrated cold (no tracking), its debug sheet in its
    record, ``max_pixels``: a larger frame is not decoded (``too_large``), ``lens``: the
    lens' k1 fitted (else pinhole cameras), ``fps``: the frame rate of folders of frames
    (their ``time_s``; None: no time), ``min_confidence``: a camera less sure is
    ``uncertain``, and ``check_court``: so is one that another sport's court fits more
    surely (:func:`.calibrate_image`)."""

    principal_point: np.ndarray | None = None
    track: bool = True
    fix_position: bool = True
    debug_sheets: bool = False
    max_pixels: int = MAX_PIXELS
    lens: bool = True
    fps: float | None = None
    min_confidence: float = MIN_CONFIDENCE
    check_court: bool = True


def chunk_records(chunk: Chunk, court: Court, options: RunOptions = RunOptions(), *,
                  model: ModelLines | None = None,
                  ) -> Iterator[tuple[FrameRecord, np.ndarray | None]]:
    """The records of a chunk's frames in order (:func:`chunk_results` as records), each with
    its frame's image (None for an input that gave none)."""
    for frame, result in chunk_results(chunk, court, model=model,
                                       principal_point=options.principal_point,
                                       track=options.track and not options.debug_sheets,
                                       fix_position=options.fix_position,
                                       keep_debug=options.debug_sheets,
                                       max_pixels=options.max_pixels, lens=options.lens,
                                       fps=options.fps, min_confidence=options.min_confidence,
                                       check_court=options.check_court):
        record = FrameRecord.of(frame, result)
        if options.debug_sheets and result is not None:
            record.debug_sheet = debug_sheet_jpeg(frame.image, result, court)
        yield record, frame.image


def iter_cameras(inputs: str | Path | Sequence[str | Path], court: Court | str | Path,
                 **options: Any) -> Iterator[FrameRecord]:
    """The record of every frame of the inputs, in order, from the engine of ``fivepoint
    calibrate`` (the same rows as its CSV)::

        for frame in iter_cameras("match.mp4", court="soccer"):
            frame.source, frame.frame, frame.time_s, frame.status, frame.camera, frame.std

    ``inputs``: image files, folders of frames, globs or videos; ``court``: a
    :class:`.Court`, a court name or a YAML path; ``options``: those of :class:`RunOptions`
    (``track=False``, ``lens=False``, ``fps=25``, ...). A frame that could not be read is
    a record with ``error`` set."""
    inputs, court = _named(inputs, court)
    run_options, model = RunOptions(**options), model_lines(court)
    for chunk in plan_chunks(inputs):
        with closing(chunk_records(chunk, court, run_options, model=model)) as records:
            for record, _ in records:
                yield record


#: how often (s) a parallel task sends the records it has done (and at its end)
STREAM_EVERY_S = 1.0


def stream_chunk(chunk: Chunk, court: Court | str, options: RunOptions,
                 send: Callable[[list[FrameRecord]], Any],
                 every_s: float = STREAM_EVERY_S) -> tuple[int, str | None]:
    """Calibrate one chunk (a worker's task), handing its records to ``send`` in order, in
    batches: those done every ``every_s`` seconds, the rest at its end. Returns how many it
    sent and, where its calibration raised, the error (the records sent are then those of the
    frames before it). ``court`` is a Court (it pickles) or a court name / YAML path."""
    batch: list[FrameRecord] = []
    sent, error, last = 0, None, time.monotonic()
    try:
        if not isinstance(court, Court):
            court = load_court(court)
        with closing(chunk_records(chunk, court, options)) as chunk_iter:
            for record, _ in chunk_iter:
                batch.append(record)
                if time.monotonic() - last >= every_s:
                    send(batch)
                    sent, batch, last = sent + len(batch), [], time.monotonic()
    except Exception as exc:
        error = error_message(exc)
    if batch:
        send(batch)
    return sent + len(batch), error


def run_chunk(chunk: Chunk, court: Court | str, options: RunOptions = RunOptions(),
              ) -> tuple[list[FrameRecord], str | None]:
    """Calibrate one chunk at once: the records of its frames in order and, where its
    calibration raised, the error (the records are then those of the frames before it)."""
    records: list[FrameRecord] = []
    _, error = stream_chunk(chunk, court, options, records.extend, every_s=math.inf)
    return records, error


class FrameSink(Protocol):
    """An output of a run (the CSV, the recording, the debug sheets, a progress display): it
    gets every record in plan order, with the frame's image when the run has it. A record with
    ``error`` set (an input that gave no frame) comes too: each sink decides what it writes of
    it. A sink that sets ``streams`` (see :class:`StreamingSink`) gets the records of a
    parallel run as they are done instead."""

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None: ...


class StreamingSink(FrameSink, Protocol):
    """A sink that takes a parallel run's records in any order, as they are done (so that a
    run killed outright has lost nothing written), and is told their plan order once the run
    ends or stops (:meth:`put_in_plan_order`, with every (source, frame) written, in order)."""

    streams: bool

    def put_in_plan_order(self, keys: list[tuple[str, int]]) -> None: ...


class OnChunkFailure(Protocol):
    """Called with ``(chunk, message)`` when a chunk's calibration raised."""

    def __call__(self, chunk: Chunk, message: str) -> None: ...


def error_message(exc: BaseException) -> str:
    """An exception as the one-line message a failed chunk reports."""
    return f"{type(exc).__name__}: {exc}"


def run_batch(chunks: list[Chunk], court: Court, sinks: Sequence[FrameSink], *,
              options: RunOptions = RunOptions(), runner: ParallelRunner | None = None,
              on_failure: OnChunkFailure | None = None) -> int:
    """Calibrate the chunks and write every frame's record to every sink, in plan order;
    returns how many chunks failed.

    Without ``runner`` the chunks are calibrated here, one after the other, and the sinks get
    each frame's image too; with one (:class:`~fivepoint_sports.batch.parallel.ParallelRunner`,
    local processes or a Dask cluster) the chunks finish in any order, their records coming
    as the workers send them (every :data:`STREAM_EVERY_S` seconds) without images: a sink
    that streams (:class:`StreamingSink`: the CSV) writes them at once and is told their plan
    order when the run ends or stops, the others get them in plan order, those of a chunk
    held while one before it is unfinished.

    A chunk whose calibration raises is reported to ``on_failure`` as it fails (in a parallel
    run before the records of the chunks ahead of it are written) and the run goes on; the
    records of its frames before the error are written, here as in a worker. A sink that
    raises stops the run: it gets nothing more, the others get the records it failed on and
    those held for unfinished chunks, and then the error goes on. An interrupt or a worker
    lost writes what is held too: nothing calibrated is lost. The caller opens and closes the
    sinks.
    """
    writer = _Writer(sinks)
    failures = 0
    if runner is None:
        model = model_lines(court)
        for chunk in chunks:
            error = None
            with closing(chunk_records(chunk, court, options, model=model)) as chunk_iter:
                while True:
                    try:
                        record, image = next(chunk_iter)
                    except StopIteration:
                        break
                    except Exception as exc:  # the chunk's calibration, not a sink: go on
                        error = error_message(exc)
                        break
                    writer.write(record, image)
            if error is not None:
                failures += 1
                if on_failure is not None:
                    on_failure(chunk, error)
        return failures
    streaming = [sink for sink in sinks if getattr(sink, "streams", False)]
    streamed, ordered = _Writer(streaming), _Writer([s for s in sinks if s not in streaming])
    in_order, keys = InOrder(), {}  # keys: (source, frame) of each chunk's records so far
    try:
        for outcome in runner.run(chunks, court, options):
            if outcome.finished and outcome.error is not None:
                failures += 1
                if on_failure is not None:
                    on_failure(outcome.chunk, outcome.error)
            keys.setdefault(outcome.position, []).extend((r.source, r.frame)
                                                         for r in outcome.records)
            release = in_order.add(outcome.position, outcome.records, outcome.finished)
            try:
                streamed.write_all(outcome.records)
            finally:
                ordered.write_all(release)
    except BaseException:
        streamed.write_all([], after_error=True)
        ordered.write_all(in_order.rest(), after_error=True)
        streamed.put_in_plan_order(keys, after_error=True)
        raise
    streamed.put_in_plan_order(keys)
    return failures


class _Writer:
    """Writes records to the sinks: each record to each sink once; a sink that raises gets
    nothing more (its error goes on once the others have the record)."""

    def __init__(self, sinks: Sequence[FrameSink]) -> None:
        self.sinks = list(sinks)
        self.failed: set[int] = set()
        self.unwritten: list[FrameRecord] = []

    def write(self, record: FrameRecord, image: np.ndarray | None) -> None:
        error: Exception | None = None
        for k, sink in enumerate(self.sinks):
            if k in self.failed:
                continue
            try:
                sink.write(record, image)
            except Exception as exc:
                self.failed.add(k)
                error = error or exc
        if error is not None:
            raise error

    def put_in_plan_order(self, keys: dict[int, list[tuple[str, int]]],
                          after_error: bool = False) -> None:
        """Tell the (streaming) sinks the plan order of what they were given: ``keys`` the
        (source, frame) of each chunk's records by the chunk's position."""
        order = [key for position in sorted(keys) for key in keys[position]]
        for k, sink in enumerate(self.sinks):
            if k in self.failed:
                continue
            try:
                sink.put_in_plan_order(order)  # type: ignore[attr-defined]
            except Exception:
                self.failed.add(k)
                if not after_error:
                    raise

    def write_all(self, records: list[FrameRecord], after_error: bool = False) -> None:
        """Write ``records`` in order; a sink's error stops it there, the rest kept in
        :attr:`unwritten` for :meth:`write_all` ``after_error`` (the way out of a stopped run,
        which writes what it can and raises nothing)."""
        pending = self.unwritten + records
        self.unwritten = []
        for i, record in enumerate(pending):
            try:
                self.write(record, None)
            except Exception:
                if not after_error:
                    self.unwritten = pending[i + 1:]
                    raise


class InOrder:
    """Releases the chunks' records (or anything else per record) in plan order as they
    arrive in any order: a chunk's as they come while every chunk before it is finished, the
    others held until then."""

    def __init__(self) -> None:
        self._next = 0
        self._held: dict[int, list[Any]] = {}
        self._finished: set[int] = set()

    def add(self, position: int, records: list[Any], finished: bool = True) -> list[Any]:
        """Records of the chunk at ``position`` in the plan (``finished``: its last), and
        those held for them: the ones that may go out now."""
        self._held.setdefault(position, []).extend(records)
        if finished:
            self._finished.add(position)
        out: list[Any] = []
        while self._next in self._held:
            out.extend(self._held.pop(self._next))
            if self._next not in self._finished:
                self._held[self._next] = []  # more to come
                break
            self._next += 1
        return out

    def rest(self) -> list[Any]:
        """The records still held (chunks done after one that is not), in plan order: for a
        run that stops."""
        out = [record for position in sorted(self._held) for record in self._held[position]]
        self._held.clear()
        return out
