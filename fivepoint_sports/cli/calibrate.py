"""``fivepoint calibrate``: every frame of images, folders and videos, one CSV row each."""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from ..batch.sources import INPUT_ERRORS, expand_inputs
from ..courts.loader import load_court
from ..errors import CourtFileError
from .common import (
    check_not_an_input,
    check_output,
    console,
    err_console,
    fail,
    pixel_pair,
)


def _is_done(row: dict[str, str | None]) -> bool:
    """Whether ``--resume`` may skip the frame of a camera CSV row: a whole row (one cut short
    by a killed run has no last field) of a frame that was read. A row of an input that was
    missing or unreadable is tried again, and the new row follows it."""
    return (re.fullmatch(r"[0-9]+", row.get("frame") or "") is not None
            and list(row.values())[-1] is not None and row.get("status") not in INPUT_ERRORS)

def calibrate(
    inputs: Annotated[list[str], typer.Argument(help="Images, folders of images, globs or "
                                                     "videos.")],
    court: Annotated[str, typer.Option(help="Court name or YAML path.")],
    csv_path: Annotated[Path, typer.Option("--csv", help="Camera per frame (CONVENTIONS.md "
                                                         "columns).", dir_okay=False)],
    rrd: Annotated[Path | None, typer.Option(help="Rerun recording of every frame: the "
                                                  "bird's-eye view, the image, the 3-D camera, "
                                                  "plots. In a parallel run the frames are "
                                                  "logged by this process as their chunks "
                                                  "finish, in order, without the image.",
                                             dir_okay=False)] = None,
    resume: Annotated[bool, typer.Option(help="Continue an interrupted run: keep the CSV's "
                                              "rows and calibrate only the frames missing "
                                              "(and the inputs that were missing or "
                                              "unreadable: their new rows follow the old).")
                      ] = False,
    track: Annotated[bool, typer.Option(help="Track from frame to frame within a clip (cold "
                                             "detection after cuts).")] = True,
    fixed_position: Annotated[bool, typer.Option(help="Within a shot, fix the camera's "
                                                      "position once its frames agree on it.")
                              ] = True,
    debug_dir: Annotated[Path | None, typer.Option(help="Write a picture per frame showing the "
                                                        "line pixels, lines, fitted court and "
                                                        "points (every frame cold).",
                                                   file_okay=False)] = None,
    principal_point: Annotated[str | None, typer.Option(help="cx,cy in pixels (default: the "
                                                             "image centre).")] = None,
    workers: Annotated[int, typer.Option(min=0, help="Local processes calibrating clips and "
                                                     "chunks of clips at once; 1: in this "
                                                     "process; 0: one per CPU core.")] = 1,
    chunk_frames: Annotated[int | None, typer.Option(
        min=0, help="Frames (or images of a folder) per parallel task, default 500; 0: "
                    "whole clips. Tracking starts cold at each "
                    "chunk. Given to a serial run, it chunks the same way (and gives the same "
                    "rows as a parallel run).")] = None,
    scheduler: Annotated[str | None, typer.Option(help="tcp://HOST:PORT of a Dask distributed "
                                                       "scheduler: run the chunks on its "
                                                       "cluster instead of --workers (needs the "
                                                       "distributed package, the `dask` extra; "
                                                       "the workers must "
                                                       "read the inputs at the same absolute "
                                                       "paths).")] = None,
    spawn: Annotated[bool, typer.Option(help="Open a rerun viewer, where one is available.")
                     ] = False,
    serve: Annotated[bool, typer.Option(help="Serve the rerun web viewer on localhost.")
                     ] = False,
    quiet: Annotated[bool, typer.Option(help="No progress or summary.")] = False,
) -> None:
    """Calibrate every frame automatically: one CSV row per frame, written as it is done."""
    from contextlib import ExitStack

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    from ..batch.parallel import ParallelError, ParallelRunner
    from ..batch.plan import DEFAULT_CHUNK_FRAMES, plan_chunks, total_expected
    from ..batch.run import InOrder, iter_chunk
    from ..frames.result import FrameRecord
    from ..outputs.camera_csv import STD_COLUMNS, CameraCsvWriter, read_camera_csv
    from ..outputs.debug_sheet import debug_picture
    from ..register.model import model_lines

    try:
        court_model = load_court(court)
        pp = None if principal_point is None else pixel_pair(principal_point,
                                                              "--principal-point")
    except (CourtFileError, ValueError) as exc:
        raise fail(str(exc)) from None
    check_output(csv_path, "--csv")
    check_output(rrd, "--rrd")
    inputs = expand_inputs(inputs)  # folders listed once (plan_chunks keeps files as they are)
    check_not_an_input([("--csv", csv_path), ("--rrd", rrd)], inputs)
    done: frozenset[tuple[str, int]] = frozenset()
    if resume and csv_path.exists():
        try:
            done = frozenset((r["source"], int(r["frame"])) for r in read_camera_csv(csv_path)
                             if _is_done(r))
        except ValueError as exc:  # names the file
            raise fail(f"--resume: {exc}") from None
        except OSError as exc:
            raise fail(f"--resume: cannot read {str(csv_path)!r} ({exc.strerror})") from None
    if debug_dir is not None:
        try:
            debug_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise fail(f"--debug-dir: cannot create {str(debug_dir)!r} ({exc.strerror})") from None
    parallel = scheduler is not None or workers != 1
    if parallel and chunk_frames is None:
        chunk_frames = DEFAULT_CHUNK_FRAMES
    chunks = plan_chunks(inputs, chunk_frames, done)
    runner = None
    if parallel:
        import os

        local = min(workers or os.cpu_count() or 1, max(len(chunks), 1))  # no idle processes
        runner = ParallelRunner(workers=local, scheduler=scheduler)
        try:
            runner.start()
        except ParallelError as exc:
            raise fail(str(exc)) from None
    counts: dict[str, int] = {}
    bad_inputs = 0
    failed_chunks = 0
    extra = ["method", "matched_fraction", "time_ms", *STD_COLUMNS]
    recording = None
    total = total_expected(chunks)
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[fps]:.1f} frames/s"), TimeRemainingColumn(),
                        console=err_console, disable=quiet, transient=True)
    try:
        with ExitStack() as stack:
            if runner is not None:
                stack.enter_context(runner)
            try:  # the CSV first: its errors are the likelier, and leave no recording behind
                out = stack.enter_context(CameraCsvWriter(csv_path, extra_columns=extra,
                                                          append=resume))
            except (OSError, ValueError) as exc:  # ValueError: changed since --resume read it
                raise fail(f"--csv: cannot write {str(csv_path)!r} "
                            f"({getattr(exc, 'strerror', None) or exc})") from None
            lost = [c for c in extra if c not in out.columns]
            if lost:  # an older version's file: its rows go on with its own columns
                err_console.print(f"[yellow]{escape(str(csv_path))} has no column "
                                  f"{', '.join(lost)}: the new rows leave them out[/]")
            if rrd is not None:
                from ..outputs.recording import Recording

                try:
                    recording = stack.enter_context(Recording(rrd, court_model, spawn=spawn,
                                                              serve=serve))
                except (OSError, RuntimeError) as exc:  # rerun reports a file it cannot create
                    raise fail(f"--rrd: {exc}") from None
            stack.enter_context(progress)
            task = progress.add_task("calibrating", total=total, fps=0.0)
            t_start = time.perf_counter()
            n_done = 0

            def write(record: FrameRecord) -> None:
                nonlocal bad_inputs, n_done
                if record.error:
                    bad_inputs += 1
                    counts[record.error] = counts.get(record.error, 0) + 1
                    err_console.print(f"[yellow]{escape(record.source)}: {record.error}[/]")
                else:
                    key = record.method if record.status == "ok" else record.status
                    counts[key] = counts.get(key, 0) + 1
                out.write(**record.csv_fields())
                n_done += 1
                elapsed = time.perf_counter() - t_start
                progress.update(task, advance=1, fps=n_done / elapsed if elapsed > 0 else 0.0)

            if runner is None:
                model = model_lines(court_model)
                for chunk in chunks:
                    for frame, result in iter_chunk(
                            chunk, court_model, model=model, principal_point=pp,
                            track=track and debug_dir is None, fix_position=fixed_position,
                            keep_debug=debug_dir is not None):
                        write(FrameRecord.of(frame, result))
                        if result is None:
                            continue
                        if recording is not None:
                            recording.log_frame(index=frame.index, time_s=frame.time_s,
                                                image=frame.image, result=result)
                        if debug_dir is not None:
                            debug_picture(debug_dir, frame, result, court_model)
            else:
                in_order = InOrder()
                for outcome in runner.run(chunks, court_model, principal_point=pp,
                                          track=track, fix_position=fixed_position,
                                          debug_dir=debug_dir):
                    if outcome.error is not None:
                        failed_chunks += 1
                        err_console.print(f"[red]{escape(outcome.chunk.label)} failed: "
                                          f"{escape(outcome.error)}[/]")
                    for record in outcome.records:  # the whole chunk, flushed row by row
                        write(record)
                    if recording is not None:
                        for record in in_order.add(outcome.position, outcome.records):
                            if not record.error:
                                recording.log_frame(index=record.frame, time_s=record.time_s,
                                                    image=None, result=record.result(),
                                                    image_size=record.image_size)
    except KeyboardInterrupt:
        err_console.print(f"interrupted: every frame done is in {csv_path} (--resume goes on)")
        raise typer.Exit(130) from None
    except ParallelError as exc:
        raise fail(f"{exc}; every frame done is in {csv_path} (--resume goes on)") from None
    except OSError as exc:  # a disk full, a folder gone: the rows written so far stay
        raise fail(f"{exc}; every frame done is in {csv_path} (--resume goes on)") from None
    if not quiet:
        summary = ", ".join(f"{k}: {v}" for k, v in sorted(counts.items()))
        console.print(f"{sum(counts.values())} frames -> {csv_path}"
                      + (f" ({summary})" if summary else "")
                      + (f"; recording in {rrd}" if rrd is not None else ""))
    if failed_chunks:
        err_console.print(f"[red]{failed_chunks} chunk(s) failed: --resume calibrates their "
                          "frames[/]")
    if bad_inputs or failed_chunks:
        raise typer.Exit(1)
