"""Batches of inputs: every frame in order, tracked within each clip or folder of frames; the
same work split into chunks that run in local processes or on a Dask cluster.

A run is planned as :class:`Chunk` s: one video's frames ``start..stop-1``, or consecutive
images of one folder. A chunk is calibrated on its own (:func:`iter_chunk`): it builds its own
:class:`~fivepoint_sports.tracking.Tracker`, which cold-starts at the chunk's first frame, so a
chunked run gives the same rows in one process (:func:`calibrate_inputs` with ``chunk_frames``)
as in many (:class:`ParallelRunner`, :func:`run_chunk`), whatever order the chunks finish in.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from itertools import groupby
from pathlib import Path
from typing import Any, NamedTuple

import cv2
import numpy as np

from .camera import Camera
from .courts import Court
from .pipeline import FrameResult, calibrate_image
from .refinement import STD_NAMES
from .registration import ModelLines, model_lines
from .sources import VIDEO_SUFFIXES, Frame, expand_inputs, read_frames
from .tracking import Tracker

#: frames per task of a parallel run unless told otherwise
DEFAULT_CHUNK_FRAMES = 500


def _is_video(path: str) -> bool:
    return Path(path).suffix.lower() in VIDEO_SUFFIXES


def sequences(paths: list[str]) -> list[list[str]]:
    """Inputs that follow one another as one camera's frames: each video alone, the images of
    one folder together (in name order); tracking runs within a sequence, a cut restarts it."""
    def key(p: str) -> tuple[str, str]:
        return ("video", p) if _is_video(p) else ("images", str(Path(p).parent))

    return [list(group) for _, group in groupby(paths, key=key)]


def _video_length(path: str) -> int:
    """Frames of a video as its container says: 0 when it does not say, 1 when the file cannot
    be opened (it will give one row saying why)."""
    cap = cv2.VideoCapture(path)
    try:
        return max(int(cap.get(cv2.CAP_PROP_FRAME_COUNT)), 0) if cap.isOpened() else 1
    finally:
        cap.release()


# -- planning --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Chunk:
    """One task: frames ``start .. stop - 1`` of one video (``stop`` None: to its end), or the
    images ``sources`` of one folder, in order.

    Frames listed in ``skip`` (source, frame) are already done: they are read and tracked
    through (so that the frames after them track as they did) but not returned. ``files`` are
    the absolute paths read (``sources`` are the names as given, written to the CSV);
    ``expected`` is how many frames the chunk should return (0 when unknown).
    """

    sources: tuple[str, ...]
    files: tuple[str, ...]
    video: bool
    start: int = 0
    stop: int | None = None
    skip: frozenset[tuple[str, int]] = frozenset()
    expected: int = 0

    @property
    def label(self) -> str:
        if self.video:
            end = "end" if self.stop is None else str(self.stop - 1)
            return f"{self.sources[0]} frames {self.start}-{end}"
        if len(self.sources) == 1:
            return self.sources[0]
        return f"{self.sources[0]} .. {self.sources[-1]} ({len(self.sources)} images)"


def _bounds(n: int, step: int | None) -> list[tuple[int, int | None]]:
    """Chunk boundaries of a video of ``n`` frames (0: unknown); the last runs to the end."""
    if not step or n <= step:
        return [(0, None)]
    starts = list(range(0, n, step))
    return [(s, s + step) for s in starts[:-1]] + [(starts[-1], None)]


def plan_chunks(inputs: list[str], chunk_frames: int | None = None,
                done: Iterable[tuple[str, int]] = frozenset()) -> list[Chunk]:
    """The chunks of a run, in input order.

    ``chunk_frames`` frames (or images of one folder) per chunk; None or 0: one chunk per video
    and per folder sequence. Frames in ``done`` (source, frame) are not calibrated again: a
    chunk with every frame done is dropped, the others start at their first missing frame
    (a cold start there) and stop after their last one, the done frames in between skipped.
    """
    if chunk_frames is not None and chunk_frames < 0:
        raise ValueError(f"chunk_frames must be >= 0, got {chunk_frames}")
    step = chunk_frames or None
    done_by_source: dict[str, set[int]] = {}
    for source, index in done:
        done_by_source.setdefault(source, set()).add(int(index))
    chunks: list[Chunk] = []
    for group in sequences(expand_inputs(inputs)):
        if _is_video(group[0]):
            for path in group:
                chunks.extend(_video_chunks(path, step, done_by_source.get(path, set())))
            continue
        for i in range(0, len(group), step or len(group)):
            piece = group[i:i + (step or len(group))]
            missing = [k for k, p in enumerate(piece) if 0 not in done_by_source.get(p, ())]
            if not missing:
                continue
            piece = piece[missing[0]:missing[-1] + 1]
            skip = frozenset((p, 0) for p in piece if 0 in done_by_source.get(p, ()))
            chunks.append(Chunk(tuple(piece), tuple(os.path.abspath(p) for p in piece), False,
                                skip=skip, expected=len(missing)))
    return chunks


def _video_chunks(path: str, step: int | None, done: set[int]) -> list[Chunk]:
    n = _video_length(path)
    out = []
    for start, stop in _bounds(n, step):
        if stop is None and n == 0:  # length unknown: from the first missing frame to the end
            first = next(i for i in range(start, start + len(done) + 1) if i not in done)
            missing, last_stop = [first], None
        else:
            end = n if stop is None else stop
            missing = [i for i in range(start, end) if i not in done]
            if not missing:
                continue
            # the last chunk reads to the end of the video if its last frame is missing (the
            # container's count may be short), else it stops after its last missing frame
            last_stop = None if stop is None and missing[-1] == n - 1 else missing[-1] + 1
        first = missing[0]
        between = (i for i in done if i >= first) if last_stop is None else \
            (i for i in range(first, last_stop) if i in done)
        skip = frozenset((path, i) for i in between)
        out.append(Chunk((path,), (os.path.abspath(path),), True, first, last_stop, skip,
                         len(missing) if n else 0))
    return out


# -- calibrating a chunk ---------------------------------------------------------------------------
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


def calibrate_inputs(inputs: list[str], court: Court, *, principal_point: np.ndarray | None = None,
                     track: bool = True, fix_position: bool = True,
                     done: frozenset[tuple[str, int]] = frozenset(), keep_debug: bool = False,
                     chunk_frames: int | None = None,
                     ) -> Iterator[tuple[Frame, FrameResult | None]]:
    """Every frame of the inputs with its calibration (None for an input that could not be
    read: ``frame.error`` says why), in order.

    Frames listed in ``done`` (source, index) are skipped, exactly those (see
    :func:`plan_chunks`). With ``chunk_frames``, tracking restarts every that many frames, as
    in a parallel run with the same chunks (which then gives the same rows)."""
    model = model_lines(court)
    for chunk in plan_chunks(inputs, chunk_frames, done):
        yield from iter_chunk(chunk, court, model=model, principal_point=principal_point,
                              track=track, fix_position=fix_position, keep_debug=keep_debug)


# -- rows as plain data ----------------------------------------------------------------------------
#: the CSV's columns of the standard deviations (FrameResult.std): focal (px), centre (m),
#: pan, tilt and roll (deg)
STD_COLUMNS = tuple(f"std_{name}" for name in STD_NAMES)


@dataclass
class FrameRecord:
    """A frame's CSV row as plain, picklable data (what a worker sends back), with what the
    recording needs besides the image. ``error`` is set (``missing``, ``unreadable``, ...)
    for an input that could not be read; ``camera`` is :meth:`Camera.to_dict`."""

    source: str
    frame: int
    time_s: float | None
    status: str
    error: str = ""
    camera: dict[str, Any] | None = None
    method: str = ""
    reproj_rms_px: float | None = None
    n_points: int = 0
    matched_fraction: float = 0.0
    time_ms: float = 0.0
    keypoints: dict[str, tuple[float, float]] = field(default_factory=dict)
    reference_points: dict[str, tuple[float, float]] = field(default_factory=dict)
    image_size: tuple[int, int] | None = None
    std: dict[str, float] = field(default_factory=dict)

    @classmethod
    def of(cls, frame: Frame, result: FrameResult | None) -> FrameRecord:
        if result is None:
            return cls(frame.source, frame.index, frame.time_s, frame.error, frame.error)
        size = None if frame.image is None else (frame.image.shape[1], frame.image.shape[0])
        return cls(frame.source, frame.index, frame.time_s, result.status, "",
                   None if result.camera is None else result.camera.to_dict(), result.method,
                   result.reproj_rms_px, result.n_points, round(result.matched_fraction, 4),
                   round(1e3 * result.time_s, 1), dict(result.keypoints),
                   dict(result.reference_points), size, dict(result.std))

    def camera_object(self) -> Camera | None:
        """The camera, bit for bit the one calibrated."""
        d = self.camera
        if d is None:
            return None
        return Camera.trusted(d["focal_px"], np.array(d["R"], dtype=float),
                              np.array(d["centre"], dtype=float),
                              np.array(d["principal_point"], dtype=float))

    def result(self) -> FrameResult:
        """A FrameResult without the debug evidence, e.g. for the recording."""
        return FrameResult(self.status, self.camera_object(), self.method, dict(self.keypoints),
                           dict(self.reference_points), self.reproj_rms_px,
                           self.matched_fraction, self.time_ms / 1e3, std=dict(self.std))

    def csv_fields(self) -> dict[str, Any]:
        """Keyword arguments of :meth:`CameraCsvWriter.write
        <fivepoint_sports.export.CameraCsvWriter.write>` (extra columns ``method``,
        ``matched_fraction``, ``time_ms`` and the :data:`STD_COLUMNS`)."""
        if self.error:
            return {"source": self.source, "frame": self.frame, "status": self.error}
        return {"source": self.source, "frame": self.frame, "time_s": self.time_s,
                "status": self.status, "camera": self.camera_object(),
                "reproj_rms_px": self.reproj_rms_px, "n_points": self.n_points,
                "method": self.method, "matched_fraction": self.matched_fraction,
                "time_ms": self.time_ms, **{f"std_{k}": v for k, v in self.std.items()}}


def debug_picture(debug_dir: str | Path, frame: Frame, result: FrameResult,
                  court: Court) -> Path:
    """Write the debug sheet of a frame (``<stem>[_<frame>].jpg``) and return its path; an
    OSError where it cannot be written (``cv2.imwrite`` only returns False)."""
    from .visualisation import draw_debug

    stem = Path(frame.source).stem + (f"_{frame.index:06d}" if frame.index else "")
    path = Path(debug_dir) / f"{stem}.jpg"
    if not cv2.imwrite(str(path), draw_debug(frame.image, result, court)):
        raise OSError(f"cannot write the debug picture {str(path)!r}")
    return path


def run_chunk(chunk: Chunk, court: Court | str, principal_point: np.ndarray | None = None,
              track: bool = True, fix_position: bool = True,
              debug_dir: str | None = None) -> list[FrameRecord]:
    """Calibrate one chunk (in a worker process): its frames' records, in order.

    ``court`` is a Court (it pickles) or a court name / YAML path. With ``debug_dir`` every
    frame is calibrated cold and its debug picture written there by the worker.
    """
    if isinstance(court, str):
        from .courts import load_court

        court = load_court(court)
    records = []
    for frame, result in iter_chunk(chunk, court, principal_point=principal_point,
                                    track=track and debug_dir is None,
                                    fix_position=fix_position, keep_debug=debug_dir is not None):
        if debug_dir is not None and result is not None:
            debug_picture(debug_dir, frame, result, court)
        records.append(FrameRecord.of(frame, result))
    return records


# -- parallel runs ---------------------------------------------------------------------------------
class ParallelError(RuntimeError):
    """A parallel run cannot start or go on (no dask, no scheduler, a worker process died)."""


class ChunkError(RuntimeError):
    """A chunk's task raised: the original error as text (every exception type does not
    survive pickling back to the parent)."""


def _run_chunk_guarded(*args: Any, **kwargs: Any) -> list[FrameRecord]:
    """:func:`run_chunk`, with its errors as :class:`ChunkError`."""
    try:
        return run_chunk(*args, **kwargs)
    except Exception as exc:
        raise ChunkError(f"{type(exc).__name__}: {exc}") from None


class ChunkOutcome(NamedTuple):
    """A finished chunk: its position in the plan, its records, or the error that stopped it."""

    position: int
    chunk: Chunk
    records: list[FrameRecord]
    error: str | None = None


def _message(exc: BaseException) -> str:
    return str(exc) if isinstance(exc, ChunkError) else f"{type(exc).__name__}: {exc}"


def _init_worker() -> None:  # pragma: no cover - runs in the worker processes
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops us
    cv2.setNumThreads(1)  # one process per core


class ParallelRunner:
    """Runs chunks in local processes (``workers``; 0 or None: one per CPU core) or, with
    ``scheduler`` (``tcp://host:port``), on a Dask distributed cluster, yielding each chunk as
    it finishes (any order)::

        with ParallelRunner(workers=4) as runner:
            for outcome in runner.run(plan_chunks(inputs, 500), court):
                ...

    Dask workers need fivepoint_sports installed and must read the inputs at the same
    (absolute) paths. :meth:`start` (or entering) raises :class:`ParallelError` when dask is
    not installed or the scheduler cannot be reached; leaving on an exception cancels the
    chunks not done and stops the local worker processes.
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None,
                 connect_timeout_s: float = 10.0) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.scheduler = scheduler
        self.connect_timeout_s = connect_timeout_s
        self._pool: Any = None
        self._client: Any = None
        self._futures: list[Any] = []

    def start(self) -> ParallelRunner:
        if self._pool is not None or self._client is not None:
            return self
        if self.scheduler is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_init_worker)
            return self
        try:
            import distributed
        except ImportError:
            raise ParallelError("--scheduler needs dask: pip install 'dask[distributed]' (or "
                                "the fivepoint-sports[dask] extra)") from None
        try:
            self._client = distributed.Client(self.scheduler,
                                              timeout=f"{self.connect_timeout_s}s")
        except Exception as exc:  # OSError, TimeoutError, ValueError (bad address), ...
            raise ParallelError(f"cannot reach the Dask scheduler at {self.scheduler}: "
                                f"{exc}") from None
        return self

    def __enter__(self) -> ParallelRunner:
        return self.start()

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        self.close(abort=exc_type is not None)

    def run(self, chunks: list[Chunk], court: Court | str, *,
            principal_point: np.ndarray | None = None, track: bool = True,
            fix_position: bool = True, debug_dir: str | Path | None = None,
            ) -> Iterator[ChunkOutcome]:
        """Submit every chunk, yield each as it completes. A chunk whose task raised comes
        with ``error`` (its frames stay undone: a resumed run does them)."""
        self.start()
        options = {"principal_point": principal_point, "track": track,
                   "fix_position": fix_position,
                   "debug_dir": None if debug_dir is None else os.path.abspath(debug_dir)}
        if self._client is not None:
            yield from self._run_dask(chunks, court, options)
            return
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        position = {}
        for i, chunk in enumerate(chunks):
            fut = self._pool.submit(_run_chunk_guarded, chunk, court, **options)
            position[fut] = i
            self._futures.append(fut)
        for fut in as_completed(position):
            i = position[fut]
            try:
                records = fut.result()
            except BrokenProcessPool as exc:
                raise ParallelError(f"a worker process died ({exc})") from None
            except Exception as exc:
                yield ChunkOutcome(i, chunks[i], [], _message(exc))
                continue
            yield ChunkOutcome(i, chunks[i], records)

    def _run_dask(self, chunks: list[Chunk], court: Court | str,
                  options: dict[str, Any]) -> Iterator[ChunkOutcome]:
        import distributed

        client = self._client
        court_data = client.scatter(court, broadcast=True, hash=False)
        position, futures = {}, []
        for i, chunk in enumerate(chunks):
            fut = client.submit(_run_chunk_guarded, chunk, court_data, pure=False, **options)
            position[fut.key] = i
            futures.append(fut)
        self._futures.extend(futures)
        for fut in distributed.as_completed(futures):
            i = position[fut.key]
            try:
                records = fut.result()
            except Exception as exc:  # the task's own error, KilledWorker, ...
                yield ChunkOutcome(i, chunks[i], [], _message(exc))
                continue
            yield ChunkOutcome(i, chunks[i], records)
            fut.release()

    def close(self, abort: bool = False) -> None:
        """Shut down; with ``abort``, first cancel the chunks not done and stop the workers."""
        if self._pool is not None:
            pool, self._pool = self._pool, None
            if abort:
                for fut in self._futures:
                    fut.cancel()
                for process in list((getattr(pool, "_processes", None) or {}).values()):
                    if process.is_alive():
                        process.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
        if self._client is not None:
            client, self._client = self._client, None
            try:
                if abort and self._futures:
                    client.cancel(self._futures)
            finally:
                client.close()
        self._futures = []


class InOrder:
    """Releases the chunks' records in plan order as they arrive in any order (for the rerun
    recording, whose per-frame clearing assumes frames in order)."""

    def __init__(self) -> None:
        self._next = 0
        self._held: dict[int, list[FrameRecord]] = {}

    def add(self, position: int, records: list[FrameRecord]) -> list[FrameRecord]:
        self._held[position] = records
        out: list[FrameRecord] = []
        while self._next in self._held:
            out.extend(self._held.pop(self._next))
            self._next += 1
        return out


def total_expected(chunks: Iterable[Chunk]) -> int | None:
    """Frames the chunks should give (None when a video does not say its length)."""
    chunks = list(chunks)
    if any(c.video and c.expected == 0 for c in chunks):
        return None
    return sum(c.expected for c in chunks) or None


__all__ = ["DEFAULT_CHUNK_FRAMES", "Chunk", "ChunkError", "ChunkOutcome", "FrameRecord", "InOrder",
           "ParallelError", "ParallelRunner", "calibrate_inputs",
           "debug_picture", "iter_chunk", "plan_chunks", "run_chunk", "sequences",
           "total_expected"]
