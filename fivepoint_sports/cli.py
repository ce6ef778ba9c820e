"""Command line: ``fivepoint solve | simulate | ...`` — a thin layer over the library."""

from __future__ import annotations

import json
import math
import re
import time
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer
import yaml
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .calibration import CalibrationResult, calibrate_points
from .courts import Court, CourtFileError, court_table, draw_birdseye, list_courts, load_court
from .sources import IMAGE_SUFFIXES, INPUT_ERRORS, expand_inputs

app = typer.Typer(
    help="Sports-broadcast camera calibration from court points (Chen 2016).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
# no emoji codes: a file named clip:fire:.jpg is printed as it is
console = Console(emoji=False)
err_console = Console(stderr=True, emoji=False)


def _fail(message: str) -> typer.Exit:
    """Print a user-facing error and return the exit to raise."""
    err_console.print(f"[bold red]error:[/] {escape(message)}", highlight=False)
    return typer.Exit(1)


#: what matplotlib writes without extra packages
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def _check_output(path: Path | None, option: str, suffixes: tuple[str, ...] = ()) -> None:
    """Fail before any work when ``path``, a file to write, is in no folder or (with
    ``suffixes``) of a kind that cannot be written, rather than after it."""
    if path is None:
        return
    parent = path.parent
    if not parent.is_dir():
        raise _fail(f"{option}: {str(parent)!r} is not a folder" if parent.exists() else
                    f"{option}: the folder {str(parent)!r} does not exist; create it first")
    if suffixes and path.suffix.lower() not in suffixes:
        raise _fail(f"{option}: {str(path)!r} must end in one of {', '.join(suffixes)}")


def _check_not_an_input(outputs: list[tuple[str, Path | None]], inputs: list[str]) -> None:
    """Fail where an output file is one of the inputs (writing it would destroy it), or two
    outputs are the same file."""
    seen: dict[Path, str] = {}
    for option, path in outputs:
        if path is None:
            continue
        target = path.resolve()
        if any(Path(item).resolve() == target for item in inputs):
            raise _fail(f"{option}: {str(path)!r} is one of the inputs; writing it would "
                        "destroy it")
        if target in seen:
            raise _fail(f"{option} and {seen[target]} are the same file {str(path)!r}")
        seen[target] = option


def _is_done(row: dict[str, str | None]) -> bool:
    """Whether ``--resume`` may skip the frame of a camera CSV row: a whole row (one cut short
    by a killed run has no last field) of a frame that was read. A row of an input that was
    missing or unreadable is tried again, and the new row follows it."""
    return (re.fullmatch(r"[0-9]+", row.get("frame") or "") is not None
            and list(row.values())[-1] is not None and row.get("status") not in INPUT_ERRORS)


# -- solve -----------------------------------------------------------------------------------------
def _numbers(value: Any, n: int, field: str, source: str) -> np.ndarray:
    """``value`` as n finite floats, or a ValueError naming the file and field."""
    try:
        arr = np.asarray(value, dtype=float) if isinstance(value, (list, tuple)) else None
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != (n,) or not np.isfinite(arr).all():
        what = "two" if n == 2 else "three"
        raise ValueError(f"{source}: `{field}` must be {what} numbers, got {value!r}")
    return arr


def _pixel_pair(text: str, option: str) -> np.ndarray:
    """``"cx,cy"`` as two finite floats, or a ValueError naming the option."""
    try:
        values = np.array([float(v) for v in text.split(",")])
    except ValueError:
        values = np.array([])
    if values.shape != (2,) or not np.isfinite(values).all():
        raise ValueError(f"{option} must be two numbers in pixels, like 640,360; got {text!r}")
    return values


def _court_arg(name_or_path: str, params: Any = None, source: str = "") -> Court:
    """A court by name or YAML path; CourtFileError (a ValueError) says what is wrong."""
    if params is not None and not isinstance(params, dict):
        raise ValueError(f"{source}: `court_parameters` must be a mapping, got {params!r}")
    try:
        return load_court(name_or_path, **(params or {}))
    except CourtFileError as exc:
        if not params:
            raise
        # the values are the user's, in their file: say so first
        raise ValueError(f"{source}: `court_parameters` do not fit {name_or_path!r}: "
                         f"{exc}") from None


def _named_points(points: dict, court: Court, path: Path) -> tuple[list, list, list[str]]:
    """{keypoint_name: [u, v]} -> image and world points, failing on unknown names with the
    close matches."""
    x, X, names = [], [], []
    for name, uv in points.items():
        if name not in court.keypoints:
            close = court.close_matches(str(name))
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ValueError(f"{path}: `points.{name}`: court {court.name!r} has no keypoint "
                             f"{name!r}{hint} (`fivepoint courts {court.name}` lists them)")
        x.append(_numbers(uv, 2, f"points.{name}", str(path)))
        X.append(np.asarray(court.keypoints[name], dtype=float))
        names.append(str(name))
    return x, X, names


def load_points_file(path: Path, court_override: str | None = None,
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str] | None]:
    """Read a points YAML: ``image_size: [w, h]`` or ``principal_point: [cx, cy]``, and either
    ``points: [{image: [u, v], world: [x, y, z]}, ...]`` or, with ``court: NAME_OR_PATH``
    (and optionally ``court_parameters: {...}``), ``points: {keypoint_name: [u, v]}``.

    Returns image points (M, 2), world points (M, 3), the principal point and point names.
    Raises ValueError with the file and field on malformed input.
    """
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML ({exc})") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text file (not UTF-8)") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: expected a mapping with `points` and `image_size` or "
                         "`principal_point`")
    if "principal_point" in doc:
        pp = _numbers(doc["principal_point"], 2, "principal_point", str(path))
    elif "image_size" in doc:
        pp = _numbers(doc["image_size"], 2, "image_size", str(path)) / 2.0
    else:
        raise ValueError(f"{path}: give `image_size: [width, height]` or "
                         "`principal_point: [cx, cy]`")
    points = doc.get("points")
    court_name = court_override or doc.get("court")
    if isinstance(points, dict) and points:
        if court_name is None:
            raise ValueError(f"{path}: named `points` need `court: NAME` (or --court): one of "
                             f"{', '.join(list_courts())}, or a court YAML path")
        court = _court_arg(str(court_name), doc.get("court_parameters"), str(path))
        x, X, names = _named_points(points, court, path)
        return np.array(x), np.array(X), pp, names
    if not isinstance(points, list) or not points:
        raise ValueError(f"{path}: `points` must be a list of {{image: [u, v], world: [x, y, z]}} "
                         "or, with `court:`, a mapping {keypoint_name: [u, v]}")
    x, X, names = [], [], []
    for i, p in enumerate(points):
        if not isinstance(p, dict) or "image" not in p or "world" not in p:
            raise ValueError(f"{path}: `points[{i}]` needs `image: [u, v]` and `world: [x, y, z]`")
        x.append(_numbers(p["image"], 2, f"points[{i}].image", str(path)))
        X.append(_numbers(p["world"], 3, f"points[{i}].world", str(path)))
        names.append(str(p.get("name", f"#{i}")))
    return np.array(x), np.array(X), pp, names


def _result_dict(result: CalibrationResult) -> dict[str, Any]:
    cam = result.camera
    d = cam.to_dict()
    d.update(method=result.method, n_points=result.n_points, reproj_rms_px=result.rms_px,
             residuals_px=result.residuals_px.tolist(), std=result.std,
             homography=(cam.homography / cam.homography[2, 2]).tolist())
    return d


def _print_result(result: CalibrationResult, names: list[str] | None) -> None:
    cam = result.camera
    pan, tilt, roll = cam.angles_deg
    std = result.std

    def pm(key: str, fmt: str) -> str:
        return f" ± {std[key]:{fmt}}" if key in std and math.isfinite(std[key]) else ""

    table = Table(title=f"camera ({result.method}, {result.n_points} points)", show_header=False)
    table.add_row("focal", f"{cam.focal_px:.2f}{pm('focal_px', '.2f')} px")
    for i, axis in enumerate("xyz"):
        table.add_row(f"cam_{axis}", f"{cam.centre[i]:.3f}{pm('cam_' + axis, '.3f')} m")
    table.add_row("pan", f"{pan:.3f}{pm('pan_deg', '.3f')} deg")
    table.add_row("tilt", f"{tilt:.3f}{pm('tilt_deg', '.3f')} deg")
    table.add_row("roll", f"{roll:.3f}{pm('roll_deg', '.3f')} deg")
    cx, cy = cam.principal_point
    table.add_row("principal point", f"({cx:.1f}, {cy:.1f}) px")
    table.add_row("reprojection RMS", f"{result.rms_px:.3f} px")
    console.print(table)
    if names:
        per_point = Table(title="residuals")
        per_point.add_column("point")
        per_point.add_column("error (px)", justify="right")
        for name, r in zip(names, result.residuals_px):
            per_point.add_row(name, f"{r:.3f}")
        console.print(per_point)


@app.command()
def solve(
    points_file: Annotated[Path, typer.Argument(help="YAML with image_size/principal_point and "
                                                     "points.", exists=True, dir_okay=False)],
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON for machines.")] = False,
    court: Annotated[str | None, typer.Option(help="Court name or YAML path for named points "
                                                   "(overrides the file's `court`).")] = None,
) -> None:
    """Camera from hand-picked points: focal, centre, pan/tilt/roll with standard deviations."""
    try:
        x, X, pp, names = load_points_file(points_file, court)
        result = calibrate_points(x, X, pp)
    except (ValueError, OSError) as exc:  # DegenerateConfigurationError is a ValueError
        raise _fail(str(exc)) from None
    if as_json:
        typer.echo(json.dumps(_result_dict(result), indent=2))
    else:
        _print_result(result, names)


# -- calibrate -------------------------------------------------------------------------------------
@app.command()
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

    from .batch import (
        DEFAULT_CHUNK_FRAMES,
        STD_COLUMNS,
        FrameRecord,
        InOrder,
        ParallelError,
        ParallelRunner,
        debug_picture,
        iter_chunk,
        plan_chunks,
        total_expected,
    )
    from .export import CameraCsvWriter, read_camera_csv
    from .registration import model_lines

    try:
        court_model = load_court(court)
        pp = None if principal_point is None else _pixel_pair(principal_point,
                                                              "--principal-point")
    except (CourtFileError, ValueError) as exc:
        raise _fail(str(exc)) from None
    _check_output(csv_path, "--csv")
    _check_output(rrd, "--rrd")
    inputs = expand_inputs(inputs)  # folders listed once (plan_chunks keeps files as they are)
    _check_not_an_input([("--csv", csv_path), ("--rrd", rrd)], inputs)
    done: frozenset[tuple[str, int]] = frozenset()
    if resume and csv_path.exists():
        try:
            done = frozenset((r["source"], int(r["frame"])) for r in read_camera_csv(csv_path)
                             if _is_done(r))
        except ValueError as exc:  # names the file
            raise _fail(f"--resume: {exc}") from None
        except OSError as exc:
            raise _fail(f"--resume: cannot read {str(csv_path)!r} ({exc.strerror})") from None
    if debug_dir is not None:
        try:
            debug_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _fail(f"--debug-dir: cannot create {str(debug_dir)!r} ({exc.strerror})") from None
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
            raise _fail(str(exc)) from None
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
                raise _fail(f"--csv: cannot write {str(csv_path)!r} "
                            f"({getattr(exc, 'strerror', None) or exc})") from None
            lost = [c for c in extra if c not in out.columns]
            if lost:  # an older version's file: its rows go on with its own columns
                err_console.print(f"[yellow]{escape(str(csv_path))} has no column "
                                  f"{', '.join(lost)}: the new rows leave them out[/]")
            if rrd is not None:
                from .recording import Recording

                try:
                    recording = stack.enter_context(Recording(rrd, court_model, spawn=spawn,
                                                              serve=serve))
                except (OSError, RuntimeError) as exc:  # rerun reports a file it cannot create
                    raise _fail(f"--rrd: {exc}") from None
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
        raise _fail(f"{exc}; every frame done is in {csv_path} (--resume goes on)") from None
    except OSError as exc:  # a disk full, a folder gone: the rows written so far stay
        raise _fail(f"{exc}; every frame done is in {csv_path} (--resume goes on)") from None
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


# -- courts ----------------------------------------------------------------------------------------
@app.command()
def courts(
    name: Annotated[str | None, typer.Argument(help="Court name or YAML path; omit to list.")]
    = None,
    image: Annotated[Path | None, typer.Option(help="Draw a labelled bird's-eye diagram (PNG).",
                                               dir_okay=False)] = None,
) -> None:
    """List the court models, or print one court's keypoints and reference points."""
    if image is not None and name is None:
        raise _fail("--image needs a court NAME")
    _check_output(image, "--image", tuple(sorted(IMAGE_SUFFIXES)))
    try:
        if name is None:
            table = Table(title="courts (fivepoint courts NAME for the points)")
            for col in ("name", "description", "ground keypoints", "off-plane points"):
                table.add_column(col)
            for court_name in list_courts():
                c = load_court(court_name)
                table.add_row(c.name, c.description, str(len(c.ground_keypoints)),
                              str(len(c.off_plane_points)))
            console.print(table)
            return
        court = load_court(name)
        console.print(court_table(court))
        if image is not None:
            draw_birdseye(court, image)
            console.print(f"diagram written to {image}")
    except (CourtFileError, ValueError, OSError) as exc:
        raise _fail(str(exc)) from None


# -- render ----------------------------------------------------------------------------------------
def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size must look like 1280x720, got {text!r}") from None
    return w, h


@app.command()
def render(
    sport: Annotated[str, typer.Argument(help="Court name or YAML path.")],
    out: Annotated[Path, typer.Option(help="The clip to write (.mp4); the truth goes beside it.",
                                      dir_okay=False)],
    frames: Annotated[int, typer.Option(help="Number of frames.")] = 100,
    seed: Annotated[int, typer.Option(help="Random seed: same seed, same clip.")] = 0,
    size: Annotated[str, typer.Option(help="WIDTHxHEIGHT in pixels.")] = "1280x720",
    surface: Annotated[str | None, typer.Option(help="One of the court's surfaces (e.g. clay)."
                                                )] = None,
) -> None:
    """Render a broadcast-like clip with the ground truth of every frame."""
    from .render import render_clip

    try:
        with console.status(f"rendering {frames} frames of {sport}..."):
            result = render_clip(sport, out, frames=frames, seed=seed, size=_size(size),
                                 surface=surface)
    except (CourtFileError, ValueError, OSError) as exc:
        message = str(exc)  # in the options' names, not render_clip's arguments'
        for argument, option in (("out_path", "--out"), ("frames", "--frames"),
                                 ("size", "--size"), ("seed", "--seed"),
                                 ("surface", "--surface")):
            message = message.replace(f"`{argument}`", option)
        raise _fail(message) from None
    shots = f"{result.shots} shot" + ("s" if result.shots != 1 else "")
    console.print(f"{result.frames} frames ({shots}) -> {result.video}, truth in "
                  f"{result.truth_csv.name} and {result.truth_json.name} "
                  f"({result.render_fps:.1f} frames/s)")


# -- simulate --------------------------------------------------------------------------------------
@app.command()
def simulate(
    trials: Annotated[int, typer.Option(min=1, help="Trials per noise level.")] = 1000,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
    experiment: Annotated[str, typer.Option(help="fig17: noise on every point; fig18: noise on "
                                                 "one point at a time.")] = "fig17",
    plot: Annotated[Path | None, typer.Option(help="Draw the curves to this PNG (matplotlib).",
                                              dir_okay=False)] = None,
) -> None:
    """Reproduce Chen (2016) Sec. VII-A: errors of 5P-calib and 3D-calib, with and without BA."""
    from . import simulation as sim

    if experiment not in ("fig17", "fig18"):
        raise _fail(f"unknown experiment {experiment!r}: use fig17 or fig18")
    _check_output(plot, "--plot", PLOT_SUFFIXES)
    studies = [("all points", None)] if experiment == "fig17" else \
        [(f"noise on {n} only", (i,)) for i, n in enumerate("ABCDE")]
    all_rows = []
    for label, noisy in studies:
        with console.status(f"simulating ({label}, {trials} trials per level)..."):
            rows = sim.run_noise_study(trials=trials, seed=seed, noisy_points=noisy)
        all_rows.append((label, rows))
        failed = sum(r.failures for r in rows)
        table = Table(title=f"Chen 2016 Sec. VII-A, {label}: mean absolute errors, {trials} "
                            "trials per level", caption=f"T in cm, angles in deg, f in px; "
                            f"{failed} failed trials", box=box.SIMPLE_HEAD, pad_edge=False)
        for col in ("method", "sigma", "dTx", "dTy", "dTz", "dpan", "dtilt", "droll", "df"):
            table.add_column(col, justify="left" if col == "method" else "right", no_wrap=True)
        for r in rows:
            e = r.errors
            table.add_row(r.method, f"{r.sigma:.1f}",
                          *(f"{e[c]:.2f}" for c in sim.COLUMNS[:3]),
                          *(f"{e[c]:.3f}" for c in sim.COLUMNS[3:6]), f"{e['df_px']:.1f}")
        console.print(table)
        if noisy is None:
            cmp = Table(title="against the paper at sigma = 3 px", box=box.SIMPLE_HEAD,
                        pad_edge=False)
            for col in ("method", "quantity", "ours", "paper", "ours <= paper"):
                cmp.add_column(col, no_wrap=True)
            for method, what, ours, paper, ok in sim.compare_with_paper(rows):
                cmp.add_row(method, what, f"{ours:.3f}", f"{paper:.3f}",
                            "[green]yes[/]" if ok else "[red]no[/]")
            console.print(cmp)
    if plot is not None:
        written = []
        try:
            if len(all_rows) == 1:
                sim.plot_curves(all_rows[0][1], str(plot))
                written.append(plot)
            else:
                for label, rows in all_rows:
                    stem = plot.with_name(f"{plot.stem}_{label.split()[2]}{plot.suffix}")
                    sim.plot_curves(rows, str(stem), title=f"Chen 2016, Fig. 18: {label}")
                    written.append(stem)
        except (RuntimeError, OSError) as exc:
            raise _fail(str(exc)) from None
        console.print(f"plot written to {', '.join(str(w) for w in written)}")


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
