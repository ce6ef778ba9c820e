"""Parallel calibration: ``fivepoint calibrate --workers N --chunk-frames K`` and
``--scheduler`` (Dask) give the rows of a serial run with the same chunks; resume and bad
inputs work as serially."""

from __future__ import annotations

import math
import os
import pickle
import re
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from fivepoint_sports.batch import parallel
from fivepoint_sports.batch.plan import Chunk, plan_chunks
from fivepoint_sports.batch.run import InOrder, RunOptions, run_batch, run_chunk
from fivepoint_sports.cli import app
from fivepoint_sports.courts.loader import load_court
from fivepoint_sports.frames.result import TRACKED_METHODS, FrameRecord
from fivepoint_sports.outputs.camera_csv import (
    CsvSink,
    camera_from_row,
    damaged_rows,
    read_camera_csv,
    shot_starts,
)
from fivepoint_sports.synth.clip import render_clip

FRAMES = 24
runner = CliRunner(env={"COLUMNS": "200"})


@pytest.fixture(scope="module")
def clips(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    folder = tmp_path_factory.mktemp("clips")
    paths = [folder / "first.mp4", folder / "second.mp4"]
    for seed, path in enumerate(paths, start=3):
        render_clip("tennis", path, frames=FRAMES, seed=seed, size=(640, 360))
    return paths


def calibrate(*args: object) -> tuple[int, str]:
    result = runner.invoke(app, ["calibrate", *map(str, args), "--court", "tennis", "--quiet"])
    return result.exit_code, result.output


def rows_of(path: Path) -> dict[tuple[str, int], dict[str, str]]:
    rows = read_camera_csv(path)
    keyed = {(r["source"], int(r["frame"])): r for r in rows}
    assert len(keyed) == len(rows), "a (source, frame) pair is written twice"
    return keyed


def assert_same_rows(a: dict, b: dict) -> None:
    assert list(a) == list(b)  # the same rows, in plan order
    for key, row in a.items():
        for column, value in row.items():
            if column == "time_ms":  # wall-clock
                continue
            other = b[key][column]
            try:
                x, y = float(value), float(other)
            except ValueError:
                assert value == other, (key, column)
                continue
            assert math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-9), (key, column, x, y)


@pytest.fixture(scope="module")
def serial_csv(clips: list[Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("serial") / "serial.csv"
    code, output = calibrate(*clips, "--csv", out, "--chunk-frames", 10)
    assert code == 0, output
    return out


@pytest.fixture(scope="module")
def parallel_csv(clips: list[Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("parallel")
    out = folder / "parallel.csv"
    code, output = calibrate(*clips, "--csv", out, "--workers", 2, "--chunk-frames", 10,
                             "--rrd", folder / "parallel.rrd")
    assert code == 0, output
    logged = rrd_frames(folder / "parallel.rrd")
    # every frame logged by the parent, the two clips one after the other on the timeline,
    # without the image
    assert logged["plots/focal_px"] == list(range(2 * FRAMES))
    assert "image" not in logged and len(logged["world/camera"]) == 2 * FRAMES
    return out


def rrd_frames(path: Path) -> dict[str, list[int]]:
    """{entity: frames it was logged at} of a .rrd recording."""
    from rerun.chunk import RrdReader

    frames: dict[str, list[int]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.is_static or "frame" not in chunk.timeline_names:
            continue
        column = chunk.to_record_batch().column("frame").to_pylist()
        frames.setdefault(chunk.entity_path.lstrip("/"), []).extend(column)
    return frames


def test_two_workers_calibrate_every_frame(clips: list[Path], parallel_csv: Path) -> None:
    rows = rows_of(parallel_csv)
    assert sorted(rows) == sorted((str(c), i) for c in clips for i in range(FRAMES))
    assert all(r["status"] == "ok" for r in rows.values())
    for clip in clips:
        truth = [camera_from_row(r) for r in
                 read_camera_csv(clip.with_name(f"{clip.stem}_truth.csv"))]
        err = [abs(float(rows[str(clip), i]["focal_px"]) / truth[i].focal_px - 1)
               for i in range(FRAMES)]
        assert np.median(err) < 0.02


def test_parallel_rows_equal_serial_rows_with_the_same_chunks(serial_csv: Path,
                                                              parallel_csv: Path,
                                                              clips: list[Path],
                                                              tmp_path: Path) -> None:
    assert_same_rows(rows_of(parallel_csv), rows_of(serial_csv))
    # chunks begin at shot cuts, where tracking starts afresh anyway: the rows of the clips
    # calibrated whole (a chunk cut inside a shot changed most of its frames before)
    whole = tmp_path / "whole.csv"
    code, output = calibrate(*clips, "--csv", whole)
    assert code == 0, output
    assert_same_rows(rows_of(serial_csv), rows_of(whole))


def test_plan_and_resume_recompute_exactly_the_deleted_rows(clips: list[Path],
                                                            parallel_csv: Path,
                                                            tmp_path: Path) -> None:
    first, second = (str(c) for c in clips)
    deleted = {(first, i) for i in (0, 1, 13, 14, 17)} | {(second, 9), (second, 23)}
    lines = parallel_csv.read_text().splitlines(keepends=True)
    header, body = lines[0], lines[1:]
    keep = [ln for ln in body if (ln.split(",")[0], int(ln.split(",")[1])) not in deleted]
    assert len(keep) == len(body) - len(deleted)
    out = tmp_path / "resumed.csv"
    out.write_text(header + "".join(keep))
    done = frozenset(rows_of(out))
    plan = plan_chunks([first, second], 10, done)
    assert [(c.sources[0], c.start, c.stop) for c in plan] == [
        (first, 0, 2), (first, 13, 18), (second, 9, 10), (second, 23, None)]
    assert plan[1].skip == {(first, 15), (first, 16)}  # tracked through, not written again
    assert sum(c.expected for c in plan) == len(deleted)
    # told where the run's shots started, each chunk replays its shot cut off from its start
    starts = shot_starts(out)
    assert (second, 0) in starts and (first, 0) not in starts  # deleted
    plan = plan_chunks([first, second], 10, done, starts)

    def shot_start(source: str, frame: int) -> int:  # the last at or before, else the clip's
        return max((s for src, s in starts if src == source and s <= frame), default=0)

    replay = shot_start(first, 13)  # the run's chunks began at cuts: maybe before 10
    assert [(c.sources[0], c.start, c.stop) for c in plan] == [
        (first, 0, 2), (first, replay, 18), (second, shot_start(second, 9), 10),
        (second, shot_start(second, 23), None)]
    # replayed, not written again: the frames done, and the chunk before's missing ones
    assert plan[1].skip == {(first, i) for i in range(replay, 18)} - {
        (first, 13), (first, 14), (first, 17)}
    assert sum(c.expected for c in plan) == len(deleted)

    code, output = calibrate(first, second, "--csv", out, "--workers", 2, "--chunk-frames", 10,
                             "--resume")
    assert code == 0, output
    rows = read_camera_csv(out)
    assert {(r["source"], int(r["frame"])) for r in rows[len(keep):]} == deleted
    resumed, original = rows_of(out), rows_of(parallel_csv)
    assert resumed.keys() == original.keys()
    assert_same_rows({k: resumed[k] for k in original}, original)  # as if never stopped
    # nothing left to do
    code, output = calibrate(first, second, "--csv", out, "--workers", 2, "--resume")
    assert code == 0 and len(read_camera_csv(out)) == 2 * FRAMES


def test_a_serial_run_stopped_in_a_shot_and_resumed_gives_the_uninterrupted_rows(
        clips: list[Path], tmp_path: Path) -> None:
    whole, cut = tmp_path / "whole.csv", tmp_path / "cut.csv"
    code, output = calibrate(clips[1], "--csv", whole)
    assert code == 0, output
    rows = rows_of(whole)
    methods = [rows[str(clips[1]), i]["method"] for i in range(FRAMES)]
    assert methods.count("five_point") + methods.count("homography") < FRAMES // 2  # tracked
    lines = whole.read_text().splitlines(keepends=True)
    stop = next(i for i in range(13, FRAMES) if methods[i] in TRACKED_METHODS)
    cut.write_text("".join(lines[:1 + stop]))  # killed within a shot, after frame stop - 1
    code, output = calibrate(clips[1], "--csv", cut, "--resume")
    assert code == 0, output
    assert_same_rows(rows_of(cut), rows)


def test_a_missing_input_gives_its_row_and_exit_code_1(clips: list[Path],
                                                       tmp_path: Path) -> None:
    out, missing = tmp_path / "c.csv", tmp_path / "none.mp4"
    code, output = calibrate(clips[0], missing, "--csv", out, "--workers", 2,
                             "--chunk-frames", 12)
    assert code == 1 and "Traceback" not in output
    rows = rows_of(out)
    assert rows[str(missing), 0]["status"] == "missing"
    assert sum(k[0] == str(clips[0]) and r["status"] == "ok" for k, r in rows.items()) == FRAMES


def test_tasks_and_records_pickle(clips: list[Path]) -> None:
    chunk = plan_chunks([str(clips[0])], 10)[1]
    assert (chunk.start, chunk.stop, chunk.expected) == (10, 20, 10)
    assert pickle.loads(pickle.dumps(chunk)) == chunk
    records, error = run_chunk(Chunk(chunk.sources, chunk.files, True, 10, 12), "tennis")
    assert [r.frame for r in records] == [10, 11] and error is None
    again = pickle.loads(pickle.dumps(records))
    assert isinstance(again[0], FrameRecord) and again[0].camera is not None
    assert again[0].camera.to_dict() == records[0].camera.to_dict()  # bit for bit
    pickle.loads(pickle.dumps(load_court("tennis")))
    order = InOrder()
    assert order.add(1, [records[1]]) == [] and order.add(0, [records[0]]) == records
    # a run that stops writes what it holds, in plan order
    order = InOrder()
    assert order.add(2, [records[1]]) == [] and order.add(1, [records[0]]) == []
    assert order.rest() == [records[0], records[1]] and order.rest() == []


def test_scheduler_errors_are_clean(clips: list[Path], tmp_path: Path,
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "c.csv"
    with monkeypatch.context() as m:
        m.setitem(sys.modules, "distributed", None)  # as if dask were not installed
        code, output = calibrate(clips[0], "--csv", out, "--scheduler", "tcp://127.0.0.1:1")
    assert code == 1 and "needs dask" in output and "Traceback" not in output
    assert not out.exists()
    pytest.importorskip("distributed")

    class QuickRunner(parallel.ParallelRunner):
        def __init__(self, workers: int | None = None, scheduler: str | None = None) -> None:
            super().__init__(workers, scheduler, connect_timeout_s=1.0)

    monkeypatch.setattr(parallel, "ParallelRunner", QuickRunner)
    code, output = calibrate(clips[0], "--csv", out, "--scheduler", "tcp://127.0.0.1:1")
    assert code == 1 and "cannot reach the Dask scheduler" in output
    assert "Traceback" not in output


def test_dask_local_cluster_gives_the_same_rows(clips: list[Path], serial_csv: Path,
                                                tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dask.csv"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        code, output = calibrate(*clips, "--csv", out, "--chunk-frames", 10, "--scheduler",
                                 cluster.scheduler_address)
    assert code == 0, output
    assert_same_rows(rows_of(out), rows_of(serial_csv))


def test_images_of_a_folder_are_planned_in_chunks(tmp_path: Path) -> None:
    for name in ("a.png", "b.png", "c.png", "d.png", "e.png"):
        (tmp_path / name).write_bytes(b"")  # planning does not read them
    names = [str(tmp_path / n) for n in ("a.png", "b.png", "c.png", "d.png", "e.png")]
    assert [(c.sources, c.indices) for c in plan_chunks([str(tmp_path)])] == [
        (tuple(names), (0, 1, 2, 3, 4))]  # each image is the frame of its place in the folder
    plan = plan_chunks([str(tmp_path)], 2, {(names[0], 0), (names[1], 1), (names[3], 3)})
    assert [(c.sources, c.skip, c.expected, c.indices) for c in plan] == [
        ((names[2],), frozenset(), 1, (2,)), ((names[4],), frozenset(), 1, (4,))]
    plan = plan_chunks([str(tmp_path)], 3, {(names[1], 1)})
    assert [(c.sources, c.skip) for c in plan] == [(tuple(names[:3]), {(names[1], 1)}),
                                                   (tuple(names[3:]), frozenset())]


def test_a_failing_task_is_reported_and_the_others_go_on(clips: list[Path]) -> None:
    chunks = plan_chunks([str(clips[0])], 12)
    with parallel.ParallelRunner(workers=1) as pool:
        outcomes = list(pool.run([chunks[0]], "no_such_court"))
        assert len(outcomes) == 1 and outcomes[0].records == [] and outcomes[0].finished
        assert "no_such_court" in outcomes[0].error
        outcomes = list(pool.run([Chunk(chunks[1].sources, chunks[1].files, True, 12, 14)],
                                 "tennis"))
    # the records as the worker sent them, then the chunk's end
    assert [o.finished for o in outcomes] == [False] * (len(outcomes) - 1) + [True]
    assert outcomes[-1].error is None
    assert [r.frame for o in outcomes for r in o.records] == [12, 13]


def test_the_command_reports_a_failed_chunk_and_exits_1(clips: list[Path], tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    class InProcess(parallel.ParallelRunner):  # chunk 0 fails, the others run here
        def start(self) -> InProcess:
            return self

        def run(self, chunks, court, options=None):  # type: ignore[override]
            yield parallel.ChunkOutcome(0, chunks[0], [], "ValueError: boom")
            for i, chunk in enumerate(chunks[1:], start=1):
                yield parallel.ChunkOutcome(i, chunk, *run_chunk(chunk, court, options))

    monkeypatch.setattr(parallel, "ParallelRunner", InProcess)
    clip = tmp_path / "cuts.mp4"  # shots of 2-6 s at 5 frames/s: cuts at frames 22 and 29
    render_clip("tennis", clip, frames=40, seed=3, size=(640, 360), fps=5)
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(clip), "--court", "tennis", "--csv",
                                 str(out), "--workers", "2", "--chunk-frames", "20"])
    assert result.exit_code == 1 and "boom" in result.output and "--resume" in result.output
    # the second chunk begins at the first cut from frame 20 on
    assert sorted(int(r["frame"]) for r in read_camera_csv(out)) == list(range(22, 40))


class Sink:
    """A sink that keeps what it is given."""

    def __init__(self) -> None:
        self.got: list[tuple[str, int, bool]] = []

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        self.got.append((record.source, record.frame, image is not None))


def records(source: str, frames: range) -> list[FrameRecord]:
    return [FrameRecord(source, i, None, "no_fit") for i in frames]


class Scripted:
    """A runner that finishes the chunks in a given order, then (optionally) is interrupted."""

    def __init__(self, order: list[int], interrupt: bool = False) -> None:
        self.order, self.interrupt = order, interrupt

    def run(self, chunks, court, options=None):  # type: ignore[no-untyped-def]
        for i in self.order:
            yield parallel.ChunkOutcome(i, chunks[i], records(chunks[i].sources[0], range(2)))
        if self.interrupt:
            raise KeyboardInterrupt


CHUNKS = [Chunk((f"clip{i}.mp4",), (f"/clip{i}.mp4",), True) for i in range(3)]


def test_the_run_loop_writes_in_plan_order_and_keeps_what_it_holds_when_stopped() -> None:
    court = load_court("tennis")
    sink = Sink()
    assert run_batch(CHUNKS, court, [sink], runner=Scripted([2, 0, 1])) == 0  # type: ignore
    assert [s for s, _, _ in sink.got] == ["clip0.mp4"] * 2 + ["clip1.mp4"] * 2 + ["clip2.mp4"] * 2
    # stopped with chunk 1 unfinished: chunk 0's records went out at once, chunk 2's (held
    # for chunk 1) on the way out
    sink = Sink()
    with pytest.raises(KeyboardInterrupt):
        run_batch(CHUNKS, court, [sink], runner=Scripted([2, 0], interrupt=True))  # type: ignore
    assert [s for s, _, _ in sink.got] == ["clip0.mp4"] * 2 + ["clip2.mp4"] * 2


class Streamed:
    """A runner whose workers send their chunks' records in pieces, chunk 1's first; the test
    looks at the sinks between pieces (``check``), and it may be interrupted at the end."""

    def __init__(self, check: Callable[[int], None], interrupt: bool = False) -> None:
        self.check, self.interrupt = check, interrupt

    def run(self, chunks, court, options=None):  # type: ignore[no-untyped-def]
        pieces = [(1, range(0, 2), False), (0, range(0, 1), False), (1, range(2, 3), True),
                  (0, range(1, 2), not self.interrupt)]
        for k, (i, frames, finished) in enumerate(pieces):
            yield parallel.ChunkOutcome(i, chunks[i], records(chunks[i].sources[0], frames),
                                        finished=finished)
            self.check(k)
        if self.interrupt:
            raise KeyboardInterrupt


def test_the_csv_takes_records_as_they_come_and_ends_in_plan_order(tmp_path: Path) -> None:
    court, out = load_court("tennis"), tmp_path / "c.csv"
    plan_order = [("clip0.mp4", 0), ("clip0.mp4", 1), ("clip1.mp4", 0), ("clip1.mp4", 1),
                  ("clip1.mp4", 2)]

    def in_csv() -> list[tuple[str, int]]:
        return [(r["source"], int(r["frame"])) for r in read_camera_csv(out)]

    def check(k: int) -> None:  # after each piece: the CSV has it, the recording waits
        assert in_csv() == [plan_order[i] for i in [2, 3, 0, 4, 1][:[2, 3, 4, 5][k]]]
        held = plan_order[:2] if interrupt else plan_order  # chunk 1 waits for chunk 0's end
        assert [(s, f) for s, f, _ in ordered.got] == [[], plan_order[:1], plan_order[:1],
                                                       held][k]

    for interrupt in (False, True):
        ordered = Sink()  # a sink of plan order only, as the recording is
        with CsvSink(out) as csv_sink:
            try:
                run_batch(CHUNKS[:2], court, [csv_sink, ordered],
                          runner=Streamed(check, interrupt))  # type: ignore[arg-type]
            except KeyboardInterrupt:
                assert interrupt
        assert in_csv() == plan_order  # stopped or not, the rows end in plan order
        assert [(s, f) for s, f, _ in ordered.got] == plan_order
        assert damaged_rows(out) == []


class Failing(Sink):
    """A sink whose disk fills up at its ``n``-th record."""

    def __init__(self, n: int) -> None:
        super().__init__()
        self.n = n

    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        if len(self.got) + 1 == self.n:
            raise OSError("disk full")
        super().write(record, image)


def test_a_sink_that_fails_stops_the_run_and_the_others_get_every_record() -> None:
    court = load_court("tennis")
    sink, failing = Sink(), Failing(2)  # fails on chunk 0's second record
    with pytest.raises(OSError, match="disk full"):
        run_batch(CHUNKS, court, [failing, sink], runner=Scripted([1, 0, 2]))  # type: ignore
    # the run stopped after chunks 1 and 0 came in: the healthy sink has both (chunk 1's held
    # for 0, then written on the way out), each record once, in plan order
    assert [s for s, _, _ in sink.got] == ["clip0.mp4"] * 2 + ["clip1.mp4"] * 2
    assert failing.got == [("clip0.mp4", 0, False)]


def test_a_serial_chunk_that_raises_is_reported_and_the_others_go_on(
        clips: list[Path], monkeypatch: pytest.MonkeyPatch) -> None:
    import fivepoint_sports.batch.run as run

    calibrate_image = run.calibrate_image

    def failing(image, court, *args, **kw):  # type: ignore[no-untyped-def]
        failing.calls += 1
        if failing.calls == 2:  # the first chunk's second frame
            raise RuntimeError("boom")
        return calibrate_image(image, court, *args, **kw)

    failing.calls = 0
    monkeypatch.setattr(run, "calibrate_image", failing)
    chunks = [Chunk((str(c),), (str(c),), True, 0, 3) for c in clips]
    sink, failures = Sink(), []
    n = run_batch(chunks, load_court("tennis"), [sink], options=RunOptions(track=False),
                  on_failure=lambda chunk, message: failures.append((chunk, message)))
    assert n == 1 and failures == [(chunks[0], "RuntimeError: boom")]
    assert sink.got == [(str(clips[0]), 0, True)] + [(str(clips[1]), i, True) for i in range(3)]
    # a worker's task keeps the same: the frames before the error, and the error
    failing.calls = 0
    records, error = run_chunk(chunks[0], "tennis", RunOptions(track=False))
    assert [r.frame for r in records] == [0] and error == "RuntimeError: boom"


def test_a_parallel_debug_run_writes_the_sheets_a_serial_one_does(clips: list[Path],
                                                                   tmp_path: Path) -> None:
    import cv2

    folder = tmp_path / "frames"
    folder.mkdir()
    cap = cv2.VideoCapture(str(clips[0]))
    for i in range(4):
        ok, image = cap.read()
        assert ok and cv2.imwrite(str(folder / f"f{i}.png"), image)
    cap.release()
    sheets = {}
    for how in (["--workers", "1"], ["--workers", "2", "--chunk-frames", "2"]):
        debug = tmp_path / how[1]
        code, output = calibrate(folder, "--csv", tmp_path / f"{how[1]}.csv", "--debug-dir",
                                 debug, *how)
        assert code == 0, output
        sheets[how[1]] = {p.name: p.read_bytes() for p in debug.iterdir()}
    assert sorted(sheets["1"]) == [f"f{i}.jpg" for i in range(4)]
    assert sheets["1"] == sheets["2"]  # drawn by the workers, written by the parent


def _started(out: Path, rows: int, proc: subprocess.Popen[bytes], timeout_s: float = 120.0
             ) -> None:
    """Wait until the run writing ``out`` has written ``rows`` rows."""
    import time

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") > rows:
            return
        time.sleep(0.05)
    raise AssertionError(f"the run wrote fewer than {rows} rows")


def test_sigterm_stops_a_run_as_ctrl_c_does(clips: list[Path], tmp_path: Path) -> None:
    import signal

    out = tmp_path / "cams.csv"
    proc = subprocess.Popen([sys.executable, "-m", "fivepoint_sports.cli", "calibrate",
                             *map(str, clips), "--court", "tennis", "--csv", str(out),
                             "--no-track"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _started(out, 3, proc)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143
    assert b"terminated: every frame done is in" in err and b"Traceback" not in err
    rows = list(read_camera_csv(out))
    assert 3 <= len(rows) < 2 * FRAMES and all(r["h33"] for r in rows)


def test_workers_exit_when_their_parent_is_killed(clips: list[Path], tmp_path: Path) -> None:
    import os
    import signal
    import time

    out = tmp_path / "cams.csv"
    proc = subprocess.Popen([sys.executable, "-m", "fivepoint_sports.cli", "calibrate",
                             *map(str, clips), "--court", "tennis", "--csv", str(out),
                             "--no-track", "--workers", "2", "--chunk-frames", "6", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _started(out, 1, proc)
    children = [int(p) for p in Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
                .read_text().split()]
    assert children  # the workers (and the resource tracker)
    proc.send_signal(signal.SIGKILL)
    proc.wait()

    def alive(pid: int) -> bool:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"

    deadline = time.monotonic() + 15 * parallel.PARENT_POLL_S + 10
    while time.monotonic() < deadline and any(alive(p) for p in children):
        time.sleep(0.2)
    assert not any(alive(p) for p in children)


def test_a_parallel_run_writes_rows_as_they_are_done_and_a_kill_loses_none(
        clips: list[Path], tmp_path: Path) -> None:
    out = tmp_path / "cams.csv"
    args = [sys.executable, "-m", "fivepoint_sports.cli", "calibrate", *map(str, clips),
            "--court", "tennis", "--csv", str(out), "--no-track", "--workers", "2", "--quiet"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _started(out, 2, proc)  # each clip is one chunk: rows before either is finished
    proc.kill()
    proc.wait()
    assert damaged_rows(out) == []
    rows = rows_of(out)
    assert 2 <= len(rows) and all(sum(s == str(c) for s, _ in rows) < FRAMES for c in clips)
    done = subprocess.run([*args, "--resume"], capture_output=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert sorted(rows_of(out)) == sorted((str(c), i) for c in clips for i in range(FRAMES))


def test_a_dask_scheduler_that_dies_gives_one_message_and_keeps_the_rows(
        clips: list[Path], tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler",
                                  "--port", str(port), "--no-dashboard"],
                                 stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                               "--nthreads", "1", "--no-dashboard"], stderr=subprocess.DEVNULL)
    out = tmp_path / "c.csv"
    try:
        run = subprocess.Popen([sys.executable, "-m", "fivepoint_sports.cli", "calibrate",
                                *map(str, clips), "--court", "tennis", "--csv", str(out),
                                "--scheduler", address, "--chunk-frames", "2", "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env={**os.environ, "COLUMNS": "500"})
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and (not out.exists() or len(
                out.read_text().splitlines()) < 5):
            time.sleep(0.2)
        scheduler.kill()
        stdout, stderr = run.communicate(timeout=60)
    finally:
        for process in (scheduler, worker):
            process.kill()
            process.wait()
    assert run.returncode == 1 and len(stderr.strip().splitlines()) == 1, stderr
    (line,) = stderr.strip().splitlines() or [stderr]  # no traceback of the client's before it
    assert re.fullmatch(rf"error: lost the Dask scheduler at {address} \(\w+\); every frame "
                        rf"done is in {re.escape(str(out))} \(--resume goes on\)", line), line
    rows = rows_of(out)
    assert 4 <= len(rows) < 2 * FRAMES and all(r["status"] == "ok" for r in rows.values())
