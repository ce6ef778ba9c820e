"""``fivepoint calibrate``: every frame of images, folders and videos, one CSV row each."""

from __future__ import annotations

import logging
import os
import signal
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.markup import escape

from ..batch.plan import (
    DEFAULT_CHUNK_FRAMES,
    Chunk,
    parallel_chunk_frames,
    plan_chunks,
    total_expected,
)
from ..batch.sources import MAX_PIXELS, expand_inputs
from ..courts.loader import load_court
from ..courts.model import Court
from ..errors import CourtFileError
from ..frames.confidence import MIN_CONFIDENCE
from ..media import is_video
from ..outputs.camera_csv import (
    CsvSink,
    DamagedCsvError,
    done_frames,
    repair_camera_csv,
    shot_starts,
)
from .common import (
    COURT_METAVAR,
    COURT_NAMES,
    check_not_an_input,
    check_output,
    console,
    err_console,
    fail,
    pixel_pair,
)

if TYPE_CHECKING:  # the run loop and what it writes are imported when a run starts
    import numpy as np

    from ..batch.run import FrameSink
    from ..frames.result import FrameRecord

# the options of ``calibrate``: a line of help each, the details in README.md
Inputs = Annotated[list[str], typer.Argument(
    help="Images, folders of images, globs or videos.", metavar="INPUT", show_default=False)]
CourtName = Annotated[str, typer.Option(
    "--court", help=f"Court: {COURT_NAMES} or a court YAML path.", metavar=COURT_METAVAR,
    show_default=False)]
CsvPath = Annotated[Path, typer.Option(
    "--csv", help="The camera of every frame (CONVENTIONS.md columns).", dir_okay=False,
    metavar="FILE.csv", show_default=False)]
RrdPath = Annotated[Path | None, typer.Option(
    "--rrd", help="A rerun recording (in a parallel run, no images).",
    dir_okay=False, metavar="FILE.rrd")]
OverlayPath = Annotated[Path | None, typer.Option(
    "--overlay", help="An .mp4: the frames with the court drawn (serial).",
    dir_okay=False, metavar="FILE.mp4")]
Resume = Annotated[bool, typer.Option(
    "--resume", help="Go on with an interrupted run: the missing frames.")]
Repair = Annotated[bool, typer.Option(
    "--repair", help="With --resume: keep a damaged CSV's whole rows.")]
Overwrite = Annotated[bool, typer.Option("--overwrite", help="Replace an existing --csv.")]
Track = Annotated[bool, typer.Option(help="Track within a clip (cold detection after cuts).")]
Lens = Annotated[bool, typer.Option(help="Fit the lens' distortion (k1); --no-lens: pinhole.")]
FixedPosition = Annotated[bool, typer.Option(
    help="Fix a shot's camera position once its frames agree.")]
MaxPixels = Annotated[int, typer.Option(
    min=1, help="Skip larger frames undecoded (status too_large).", metavar="N")]
Fps = Annotated[float | None, typer.Option(
    min=1e-3, max=1000.0, help="Frame rate of stills: time_s = frame / FPS.", metavar="FPS")]
MinConfidence = Annotated[float, typer.Option(
    min=0.0, max=1.0, help="A camera less sure than this is 'uncertain'.", metavar="P")]
DebugDir = Annotated[Path | None, typer.Option(
    help="Write a debug sheet per frame (every frame cold).", file_okay=False, metavar="DIR")]
PrincipalPoint = Annotated[str | None, typer.Option(
    help="Principal point in pixels (default: image centre).", metavar="CX,CY")]
Workers = Annotated[int, typer.Option(
    min=0, help="Processes at once (1: this one, 0: one per core).", metavar="N")]
ChunkFrames = Annotated[int | None, typer.Option(
    min=0, help="Frames per parallel task (default 500; 0: whole clips).", metavar="N")]
Scheduler = Annotated[str | None, typer.Option(
    help="Run on the Dask cluster of tcp://HOST:PORT.", metavar="URL")]
Spawn = Annotated[bool, typer.Option(
    "--spawn", help="Open a rerun viewer, where one is available.")]
Serve = Annotated[bool, typer.Option("--serve", help="Serve the rerun web viewer on localhost.")]
Quiet = Annotated[bool, typer.Option("--quiet", help="No progress bar or summary.")]


def calibrate(
    inputs: Inputs,
    court: CourtName,
    csv_path: CsvPath,
    rrd: RrdPath = None,
    overlay: OverlayPath = None,
    resume: Resume = False,
    repair: Repair = False,
    overwrite: Overwrite = False,
    track: Track = True,
    fixed_position: FixedPosition = True,
    lens: Lens = True,
    max_pixels: MaxPixels = MAX_PIXELS,
    fps: Fps = None,
    min_confidence: MinConfidence = MIN_CONFIDENCE,
    debug_dir: DebugDir = None,
    principal_point: PrincipalPoint = None,
    workers: Workers = 1,
    chunk_frames: ChunkFrames = None,
    scheduler: Scheduler = None,
    spawn: Spawn = False,
    serve: Serve = False,
    quiet: Quiet = False,
) -> None:
    """Calibrate every frame of videos and images automatically.

    One CSV row per frame, written as it is done: the camera, or a status that says why
    there is none. A clip is tracked from frame to frame; an interrupted run goes on with
    --resume; --workers or --scheduler run it in parallel.

    \b
    Example:
      fivepoint calibrate match.mp4 --court soccer --csv cameras.csv \\
          --rrd cameras.rrd
    """
    from ..batch.parallel import ParallelError
    from ..batch.run import RunOptions, run_batch

    try:
        court_model = load_court(court)
        pp = None if principal_point is None else pixel_pair(principal_point,
                                                              "--principal-point")
    except (CourtFileError, ValueError) as exc:
        raise fail(str(exc)) from None
    check_output(csv_path, "--csv")
    for path, option in ((rrd, "--rrd"), (overlay, "--overlay")):
        check_output(path, option)
    inputs = expand_inputs(inputs)  # folders listed once (plan_chunks keeps files as they are)
    check_not_an_input([("--csv", csv_path), ("--rrd", rrd), ("--overlay", overlay)], inputs)
    parallel = scheduler is not None or workers != 1
    _check_overlay(overlay, parallel)
    _check_existing_csv(csv_path, resume, repair, overwrite)
    done, starts = _resumed(csv_path, repair) if resume else (frozenset(), None)
    _make_debug_dir(debug_dir, inputs)
    if parallel and chunk_frames is None:
        chunk_frames = _task_frames(inputs, workers, scheduler)
    # tracked, a shot cut off is replayed from its start: the rows of an uninterrupted run
    tracked = track and debug_dir is None
    chunks = plan_chunks(inputs, chunk_frames, done, starts if tracked else None, tracked)
    runner = _runner(workers, scheduler, len(chunks)) if parallel else None
    options = RunOptions(pp, track, fixed_position, debug_dir is not None, max_pixels, lens,
                         fps, min_confidence)
    progress = _Progress(chunks, quiet)
    try:
        with ExitStack() as stack:
            stack.enter_context(_terminate_as_interrupt())
            if runner is not None:
                stack.enter_context(runner)
            sinks = _open_sinks(stack, csv_path, resume, rrd, court_model, spawn, serve,
                                debug_dir, overlay and (overlay, _overlay_fps(inputs, fps)))
            sinks.append(stack.enter_context(progress))
            failed_chunks = run_batch(chunks, court_model, sinks, options=options,
                                      runner=runner, on_failure=progress.chunk_failed)
    except KeyboardInterrupt as exc:
        what = "terminated" if isinstance(exc, _Terminated) else "interrupted"
        err_console.print(f"{what}: every frame done is in {csv_path} (--resume goes on)")
        raise typer.Exit(143 if isinstance(exc, _Terminated) else 130) from None
    except (ParallelError, OSError) as exc:  # a disk full, a folder gone: the rows stay
        raise fail(f"{exc}; every frame done is in {csv_path} (--resume goes on)") from None
    _report(progress, failed_chunks, csv_path, rrd, quiet)


def _report(progress: _Progress, failed_chunks: int, csv_path: Path, rrd: Path | None,
            quiet: bool) -> None:
    """The end of a run: its summary (unless ``quiet``), the chunks that failed, and exit 1
    where an input or a chunk gave no camera rows."""
    if not quiet:
        counts = progress.summary()
        console.print(f"{sum(progress.counts.values())} frames -> {csv_path}"
                      + (f" ({counts})" if counts else "")
                      + (f"; recording in {rrd}" if rrd is not None else ""))
    for name, n in sorted(progress.better_courts.items(), key=lambda item: -item[1]):
        err_console.print(f"[yellow]{n} frame(s) fit the {name} court better than the one "
                          f"given: uncertain (--court {name}?)[/]")
    if failed_chunks:
        err_console.print(f"[red]{failed_chunks} chunk(s) failed: --resume calibrates their "
                          "frames[/]")
    if progress.bad_inputs or failed_chunks:
        raise typer.Exit(1)


class _Terminated(KeyboardInterrupt):
    """SIGTERM (what ``timeout``, docker and Slurm send), handled as Ctrl-C is."""


@contextmanager
def _terminate_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM stops the run as Ctrl-C does (the rows written stay, the
    workers are stopped); the previous handler comes back after it."""
    def handler(signum: int, frame: Any) -> None:
        raise _Terminated

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread (an embedding application): leave it alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _make_debug_dir(debug_dir: Path | None, inputs: list[str]) -> None:
    """Create ``--debug-dir``; fail where it holds inputs (its sheets would overwrite them)."""
    if debug_dir is None:
        return
    if any(Path(i).resolve().parent == debug_dir.resolve() for i in inputs):
        raise fail(f"--debug-dir: {str(debug_dir)!r} holds inputs; its sheets "
                   "(<name>.jpg) would overwrite them")
    try:
        debug_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise fail(f"--debug-dir: cannot create {str(debug_dir)!r} ({exc.strerror})") from None


def _check_existing_csv(csv_path: Path, resume: bool, repair: bool, overwrite: bool) -> None:
    """Fail before any work where the options do not say what becomes of an existing CSV's
    rows: kept (``--resume``, ``--repair`` with it) or replaced (``--overwrite``)."""
    if repair and not resume:
        raise fail("--repair goes with --resume")
    if resume and overwrite:
        raise fail("--resume keeps the CSV's rows, --overwrite replaces them: give one")
    if not resume and not overwrite and csv_path.is_file() and csv_path.stat().st_size > 0:
        raise fail(f"--csv: {str(csv_path)!r} exists; --resume goes on with its rows, "
                   "--overwrite replaces it")


def _resumed(csv_path: Path, repair: bool = False,
             ) -> tuple[frozenset[tuple[str, int]], frozenset[tuple[str, int]] | None]:
    """The (source, frame) of ``csv_path``'s rows that ``--resume`` skips and of its shots'
    cold starts (none when the file does not exist); a damaged file is refused, or with
    ``repair`` keeps its whole rows."""
    if not csv_path.exists():
        return frozenset(), frozenset()
    try:
        try:
            return done_frames(csv_path), shot_starts(csv_path)
        except DamagedCsvError:
            if not repair:
                raise
        copy, dropped = repair_camera_csv(csv_path)
        err_console.print(f"--repair: dropped {dropped} damaged row(s) of {csv_path} (the file "
                          f"as it was: {copy})")
        return done_frames(csv_path), shot_starts(csv_path)
    except ValueError as exc:  # names the file
        raise fail(f"--resume: {exc}") from None
    except OSError as exc:
        raise fail(f"--resume: cannot read {str(csv_path)!r} ({exc.strerror})") from None


def _task_frames(inputs: list[str], workers: int, scheduler: str | None) -> int:
    """Frames per task of a parallel run not told (``--chunk-frames``): enough tasks for the
    local processes (:func:`.parallel_chunk_frames`); on a cluster, the default."""
    if scheduler is not None:
        return DEFAULT_CHUNK_FRAMES
    return parallel_chunk_frames(inputs, workers or os.cpu_count() or 1)


def _runner(workers: int, scheduler: str | None, n_chunks: int) -> Any:
    """The started ParallelRunner of a parallel run (no more local processes than chunks)."""
    from ..batch.parallel import ParallelError, ParallelRunner

    local = min(workers or os.cpu_count() or 1, max(n_chunks, 1))  # no idle processes
    runner = ParallelRunner(workers=local, scheduler=scheduler)
    try:
        runner.start()
    except ParallelError as exc:
        raise fail(str(exc)) from None
    if scheduler is not None:  # its client's log lines (a lost scheduler) are ours to say
        for handler in logging.getLogger("distributed").handlers:
            handler.setLevel(logging.CRITICAL + 1)
    return runner


def _check_overlay(overlay: Path | None, parallel: bool) -> None:
    """An overlay is an .mp4 drawn from the frames this process reads (a parallel run's stay
    with its workers)."""
    if overlay is None:
        return
    if overlay.suffix.lower() != ".mp4":
        raise fail(f"--overlay: {str(overlay)!r} must be an .mp4 file")
    if parallel:
        raise fail("--overlay draws the frames this process reads: run without --workers "
                   "and --scheduler")


def _overlay_fps(inputs: list[str], fps: float | None) -> float:
    """The overlay's frame rate: the first video's, else --fps, else 25."""
    import cv2

    for path in inputs:
        if is_video(path):
            cap = cv2.VideoCapture(path)
            rate = cap.get(cv2.CAP_PROP_FPS) if cap.isOpened() else 0.0
            cap.release()
            if rate and rate > 0:
                return float(rate)
    return fps or 25.0


def _open_sinks(stack: ExitStack, csv_path: Path, resume: bool, rrd: Path | None, court: Court,
                spawn: bool, serve: bool, debug_dir: Path | None,
                overlay: tuple[Path, float] | None = None) -> list[FrameSink]:
    """The run's outputs, entered on ``stack``: the CSV first (its errors are the likelier, and
    leave no recording behind), the recording, the debug sheets, the overlay video (path and
    frame rate)."""
    try:
        csv_sink = stack.enter_context(CsvSink(csv_path, append=resume))
    except (OSError, ValueError) as exc:  # ValueError: changed since --resume read it
        raise fail(f"--csv: cannot write {str(csv_path)!r} "
                   f"({getattr(exc, 'strerror', None) or exc})") from None
    if csv_sink.missing:  # an older version's file: its rows go on with its own columns
        err_console.print(f"[yellow]{escape(str(csv_path))} has no column "
                          f"{', '.join(csv_sink.missing)}: the new rows leave them out[/]")
    sinks: list[FrameSink] = [csv_sink]
    if rrd is not None:
        from ..outputs.recording import Recording

        try:
            sinks.append(stack.enter_context(Recording(rrd, court, spawn=spawn, serve=serve)))
        except (OSError, RuntimeError) as exc:  # rerun reports a file it cannot create
            raise fail(f"--rrd: {exc}") from None
    if debug_dir is not None:
        from ..outputs.debug_sheet import DebugSheets

        sinks.append(DebugSheets(debug_dir))
    if overlay:
        from ..outputs.overlay import OverlayVideo

        sinks.append(stack.enter_context(OverlayVideo(overlay[0], court, overlay[1])))
    return sinks


class _Progress:
    """The command's own sink: the progress bar, a message per input that gave no frame and
    per failed chunk, and the counts of the summary."""

    def __init__(self, chunks: list[Chunk], quiet: bool) -> None:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeRemainingColumn,
        )

        self.counts: dict[str, int] = {}
        self.better_courts: dict[str, int] = {}  # frames another sport's court fits better
        self.bad_inputs = 0
        self._bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                             TextColumn("{task.fields[fps]:.1f} frames/s"),
                             TimeRemainingColumn(), console=err_console, disable=quiet,
                             transient=True)
        self._total = total_expected(chunks)
        self._task: Any = None
        self._done = 0
        self._start = 0.0

    def __enter__(self) -> _Progress:
        self._bar.__enter__()
        self._task = self._bar.add_task("calibrating", total=self._total, fps=0.0)
        self._start = time.perf_counter()
        return self

    def __exit__(self, *exc: Any) -> None:
        self._bar.__exit__(*exc)

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        if record.error:
            self.bad_inputs += 1
            err_console.print(f"[yellow]{escape(record.source)}: {record.error}[/]")
        key = record.error or (record.method if record.status == "ok" else record.status)
        self.counts[key] = self.counts.get(key, 0) + 1
        if record.better_court:
            self.better_courts[record.better_court] = \
                self.better_courts.get(record.better_court, 0) + 1
        self._done += 1
        elapsed = time.perf_counter() - self._start
        self._bar.update(self._task, advance=1,
                         fps=self._done / elapsed if elapsed > 0 else 0.0)

    #: counts and the bar take the records of a parallel run as they come
    streams = True

    def put_in_plan_order(self, keys: list[tuple[str, int]]) -> None:
        """Nothing to reorder."""

    def chunk_failed(self, chunk: Chunk, message: str) -> None:
        err_console.print(f"[red]{escape(chunk.label)} failed: {escape(message)}[/]")

    def summary(self) -> str:
        """``method: count, status: count, ...``, sorted."""
        return ", ".join(f"{k}: {v}" for k, v in sorted(self.counts.items()))
