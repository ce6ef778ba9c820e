"""Hostile inputs against the real command line: every case of issue 20 run as ``fivepoint``
subprocesses, with its time, its memory and what it left behind.

What it measures (one table; one row per case)
----------------------------------------------
Every input is built in a temporary folder, one subfolder per case: small broadcast clips
rendered with ``fivepoint_sports.synth.clip.render_clip`` (tennis, 640 x 360, 48 frames; for the
streaming case 600 frames at 320 x 180), frames of them written with cv2, and the hostile files
made from those (a YAML alias bomb, a PNG whose header promises 40000 x 30000 pixels in 545
bytes, an AVI cut to 40 % of its bytes, an mp4 without its ``moov`` box, court YAMLs with
coordinates no court has, a CSV with an unterminated quote in a middle row). Nothing is read
from ``../shared/data``; rendering and building are not timed.

A case is one or more ``python -m fivepoint_sports.cli ...`` runs, one after the other (a
``--resume`` after a first run, say), some stopped on the way with SIGTERM or SIGKILL once the
CSV holds a given number of rows. Columns:

* item: the item of issue 20 the case checks;
* time s: wall time of the case's runs (Python start-up included), summed;
* MB: the peak resident set of the largest process of the run's tree, the most of the case's
  runs: ``ru_maxrss`` of the ``fivepoint`` process as ``wait4`` gives it, which on Linux
  counts the children it waited for (the ``--workers`` processes; the command is started from a
  small wrapper process, since a child's ``ru_maxrss`` starts from that of the process it was
  forked from), or, where it is larger, ``VmRSS`` of the tree polled every 50 ms (a killed
  parent's workers). Not the sum of the processes;
* rc / want: the exit codes of the runs and those expected (-9: killed by SIGKILL; 143 is the
  tool's own exit after SIGTERM);
* tb: whether stdout or stderr of any run holds "Traceback" (never allowed);
* msg: whether each run's output matches its expected fragment (a regular expression; line
  breaks read as spaces, since the console wraps long messages);
* csv: whether the CSV left behind is a camera CSV (``read_camera_csv`` reads it and
  ``damaged_rows`` finds nothing) holding the expected rows, or that none was written where
  the run must stop before any frame;
* result: ok (with the rows the CSV held when a run was stopped), or FAIL with the first
  reason: a traceback, a run's exit code, a missing message, a check of the case (a process of
  a stopped run still alive: its descendants seen while it ran, and any process whose command
  line holds the case's folder, 5 s after a SIGTERM, 3 s after the parent's SIGKILL; a file
  refused but changed; ffmpeg or OpenCV lines on stderr), a CSV short of what was expected, or
  the case over its time or memory bound (60 s and 1500 MB; 20 s and 600 MB for the cases about
  size, items 1, 2, 6 and 7; 120 s for the 600-frame streaming case, whose killed run must
  leave more than 0 and fewer than a chunk's 500 rows: rows written frame by frame).

A run that goes far over its bound (twice the case's time plus 10 s, or a process of twice its
memory bound) is killed with its process group and fails.

Run
---
    python benchmarks/robustness.py                # every case, about 2 minutes on 2 cores
    python benchmarks/robustness.py --quick        # without the multi-worker kill cases, 45 s
    python benchmarks/robustness.py --only bomb_court 3    # cases by name, glob or item
    python benchmarks/robustness.py --keep DIR     # build in DIR and keep it (outputs too)

Exit status 0 when every case passes, 1 otherwise. Linux only (it reads ``/proc``).
"""

from __future__ import annotations

import argparse
import fnmatch
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from fivepoint_sports.outputs.camera_csv import damaged_rows, read_camera_csv  # noqa: E402
from fivepoint_sports.synth.clip import render_clip  # noqa: E402

ENV = {**os.environ, "COLUMNS": "300", "PYTHONPATH": os.pathsep.join(
    p for p in (str(REPO), os.environ.get("PYTHONPATH")) if p)}
CSV = "c.csv"  # each case's CSV, in its folder
CLIP_FRAMES, LONG_FRAMES, LONG_CHUNK = 48, 600, 500
TRACKED = ("tracked", "tracked_fixed")  # the methods of a frame carried from the one before

# ---------------------------------------------------------------------------------------------
# Processes


def _stat(pid: int) -> tuple[str, str] | None:
    """(state, start time) of a process, None when there is none."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return fields[0], fields[19]


def children(pid: int) -> list[int]:
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            found += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            pass
    return found


def descendants(pid: int) -> dict[int, str]:
    """{pid: start time} of the processes below ``pid``."""
    found: dict[int, str] = {}
    todo = [pid]
    while todo:
        for child in children(todo.pop()):
            st = _stat(child)
            if st is not None and child not in found:
                found[child] = st[1]
                todo.append(child)
    return found


def alive(pid: int, start: str) -> bool:
    st = _stat(pid)
    return st is not None and st[1] == start and st[0] != "Z"


def holding(text: str) -> list[int]:
    """The processes (not this one) whose command line contains ``text``."""
    pids = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if text in cmdline and int(proc.name) != os.getpid():
            pids.append(int(proc.name))
    return pids


def data_rows(path: Path) -> int:
    try:
        return max(0, path.read_bytes().count(b"\n") - 1)
    except OSError:
        return 0


@dataclass
class Stop:
    """Send ``sig`` to the run's process once its CSV holds ``after_rows`` rows."""

    sig: int
    after_rows: int


@dataclass
class Ran:
    rc: int
    seconds: float
    mb: float
    out: str
    err: str
    tree: dict[int, str] = field(default_factory=dict)  # every descendant seen while it ran
    rows_at_stop: int | None = None
    problem: str = ""  # killed by the bounds, or never stopped


#: a small process between this one and ``fivepoint``: a child's ``ru_maxrss`` starts from the
#: memory of the process it was forked from (this one holds numpy, cv2 and the renders), so the
#: wrapper forks it from its own few megabytes, waits, writes the child's peak (kB) to
#: ``argv[1]`` and ends as the child ended (the same exit code or signal)
WRAPPER = """
import os, signal, sys
pid = os.fork()
if pid == 0:
    os.execv(sys.executable, [sys.executable, "-m", "fivepoint_sports.cli", *sys.argv[2:]])
_, status, usage = os.wait4(pid, 0)
with open(sys.argv[1], "w") as fh:
    fh.write(str(usage.ru_maxrss))
if os.WIFSIGNALED(status):
    if os.WTERMSIG(status) != signal.SIGKILL:
        signal.signal(os.WTERMSIG(status), signal.SIG_DFL)
    os.kill(os.getpid(), os.WTERMSIG(status))
sys.exit(os.waitstatus_to_exitcode(status))
"""


def run_cli(args: list[str], cwd: Path, name: str, stop: Stop | None, cap_s: float,
            cap_mb: float) -> Ran:
    """One ``fivepoint`` run (under :data:`WRAPPER`, in its own process group), watched every
    50 ms: stopped as ``stop`` says, killed with its group beyond ``cap_s`` or ``cap_mb``."""
    out_path, err_path, rss_path = (cwd / f"{name}.{ext}" for ext in ("out", "err", "maxrss"))
    csv_path = cwd / CSV
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        t0 = time.monotonic()
        proc = subprocess.Popen([sys.executable, "-c", WRAPPER, str(rss_path), *args], cwd=cwd,
                                env=ENV, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                                start_new_session=True)
        tree: dict[int, str] = {}
        rows_at_stop, problem, peak = None, "", 0.0
        while True:
            pid, status = os.waitpid(proc.pid, os.WNOHANG)
            if pid:
                break
            tree.update(descendants(proc.pid))
            cli = children(proc.pid)  # the wrapper's one child
            if (stop and cli and rows_at_stop is None
                    and data_rows(csv_path) >= stop.after_rows):
                tree.update(descendants(proc.pid))
                rows_at_stop = data_rows(csv_path)
                os.kill(cli[0], stop.sig)
            rss = max((_rss_mb(p) for p in tree), default=0.0)
            peak = max(peak, rss)
            if not problem and (time.monotonic() - t0 > cap_s or rss > cap_mb):
                problem = (f"killed after {time.monotonic() - t0:.0f} s" if rss <= cap_mb
                           else f"killed at {rss:.0f} MB")
                os.killpg(proc.pid, signal.SIGKILL)
            time.sleep(0.05)
        seconds = time.monotonic() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if stop and rows_at_stop is None and not problem:
        problem = f"ended (rc {proc.returncode}) before its CSV held {stop.after_rows} rows"
    try:  # the wrapper's figure; the polled one where it has none or a killed parent's
        peak = max(peak, int(rss_path.read_text()) / 1024)  # workers, not counted, had more
    except (OSError, ValueError):
        pass
    return Ran(proc.returncode, seconds, peak, out_path.read_text(errors="replace"),
               err_path.read_text(errors="replace"), tree, rows_at_stop, problem)


def _rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def survivors(ran: Ran, folder: Path, within_s: float) -> str:
    """Why processes of a stopped run are still alive ``within_s`` after it ended, or ''."""
    deadline = time.monotonic() + within_s
    while True:
        left = [p for p, start in ran.tree.items() if alive(p, start)]
        named = holding(str(folder))
        if not left and not named:
            return ""
        if time.monotonic() > deadline:
            return (f"{len(set(left) | set(named))} process(es) alive {within_s:.0f} s later "
                    f"(pids {sorted(set(left) | set(named))})")
        time.sleep(0.1)


def reap(ran: Ran) -> None:
    """Kill what a failed run left (only processes it started, by their pid)."""
    for pid, start in ran.tree.items():
        if alive(pid, start):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


# ---------------------------------------------------------------------------------------------
# Cases


@dataclass
class Step:
    """One run: ``args`` after ``fivepoint solve`` where they start with ``solve``, else after
    ``fivepoint calibrate --csv <folder>/c.csv`` (and ``--court tennis`` unless they give one);
    the exit code and output fragment expected, an optional stop, a hook before it and a check
    after it (a reason to fail, or '')."""

    args: list[str]
    rc: int
    message: str | None = None
    stop: Stop | None = None
    before: Callable[[Path], None] | None = None
    check: Callable[[Path, Ran], str] | None = None


@dataclass
class Case:
    name: str
    item: int
    what: str
    build: Callable[[Path, Shared], None]
    steps: list[Step]
    #: the rows the CSV must hold at the end (a reason to fail, or ''); None: no CSV at all
    rows: Callable[[list[dict[str, str]], Path], str] | None
    time_s: float = 60.0
    mem_mb: float = 1500.0
    slow: bool = False


class Shared:
    """The renders the cases' inputs are made from, made once, when first wanted."""

    def __init__(self, root: Path) -> None:
        self.root = root
        root.mkdir(parents=True, exist_ok=True)
        self._frames: list[np.ndarray] | None = None

    def clip(self) -> Path:
        path = self.root / "clip.mp4"
        if not path.exists():
            render_clip("tennis", path, frames=CLIP_FRAMES, seed=4, size=(640, 360))
        return path

    def long_clip(self) -> Path:
        path = self.root / "long.mp4"
        if not path.exists():
            render_clip("tennis", path, frames=LONG_FRAMES, seed=5, size=(320, 180))
        return path

    def frames(self) -> list[np.ndarray]:
        if self._frames is None:
            cap = cv2.VideoCapture(str(self.clip()))
            self._frames = []
            while True:
                ok, image = cap.read()
                if not ok:
                    break
                self._frames.append(image)
            cap.release()
        return self._frames


# --- builders


ALIAS_BOMB = "a: &a [" + ", ".join(["lol"] * 9) + "]\n" + "".join(
    f"{b}: &{b} [" + ", ".join([f"*{a}"] * 9) + "]\n" for a, b in zip("abcdefgh", "bcdefghi"))

TENNIS = (REPO / "courts" / "tennis.yaml").read_text()
SERVICE_T, POST_TOP = '"{x}_service_t": [sx, 0]', '"{y}_net_post_top": [0, post_y, post_z]'


def court_file(old: str, new: str) -> Callable[[Path, Shared], None]:
    """The bundled tennis court with one line changed, as ``court.yaml``, and a frame."""
    assert old in TENNIS, old

    def build(d: Path, shared: Shared) -> None:
        (d / "court.yaml").write_text(TENNIS.replace(old, new, 1))
        write_frame(d, shared)
    return build


def write_frame(d: Path, shared: Shared, name: str = "frame.png", index: int = 0) -> None:
    assert cv2.imwrite(str(d / name), shared.frames()[index])


def build_bomb_court(d: Path, shared: Shared) -> None:
    (d / "bomb.yaml").write_text(ALIAS_BOMB + "name: *i\nlength: *i\n")
    write_frame(d, shared)


def build_bomb_points(d: Path, shared: Shared) -> None:
    (d / "bomb.yaml").write_text(ALIAS_BOMB + "points: *i\nimage_size: *i\n")


def points_file(image_size: str, world: str) -> Callable[[Path, Shared], None]:
    def build(d: Path, shared: Shared) -> None:
        (d / "points.yaml").write_text(
            f"image_size: {image_size}\npoints: [{{image: [1, 2], world: {world}}}]\n")
    return build


def build_huge_png(d: Path, shared: Shared) -> None:
    """A PNG whose header says 40000 x 30000 and whose data stops after four rows, then a
    frame that calibrates."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    width, height = 40000, 30000
    rows = zlib.compress((b"\x00" * (1 + 3 * width)) * 4, 9)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    (d / "huge.png").write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
                                 + chunk(b"IDAT", rows) + chunk(b"IEND", b""))
    write_frame(d, shared, "good.png")


def build_clip(d: Path, shared: Shared) -> None:
    shutil.copyfile(shared.clip(), d / "clip.mp4")


def build_long_clip(d: Path, shared: Shared) -> None:
    shutil.copyfile(shared.long_clip(), d / "long.mp4")


def write_video(path: Path, fourcc: str, frames: list[np.ndarray], keep: float) -> None:
    """A video of ``frames`` (cv2), then only the first ``keep`` of its bytes."""
    h, w = frames[0].shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*fourcc), 25, (w, h))
    for image in frames:
        writer.write(image)
    writer.release()
    data = path.read_bytes()
    path.write_bytes(data[: int(keep * len(data))])


def build_cut_avi(d: Path, shared: Shared) -> None:
    frames = shared.frames()
    write_video(d / "cut.avi", "MJPG", [frames[i % len(frames)] for i in range(100)], 0.4)


def build_no_moov(d: Path, shared: Shared) -> None:
    write_video(d / "nomoov.mp4", "mp4v", shared.frames()[:30], 0.3)
    assert b"moov" not in (d / "nomoov.mp4").read_bytes()  # cv2 writes it at the end


def build_two_frames(d: Path, shared: Shared) -> None:
    write_frame(d, shared, "a.png", 0)
    write_frame(d, shared, "b.png", 30)


# --- hooks between runs and checks after them


def snapshot(d: Path) -> None:
    shutil.copyfile(d / CSV, d / "before.csv")


def unchanged(d: Path, ran: Ran) -> str:
    return "" if (d / CSV).read_bytes() == (d / "before.csv").read_bytes() else "CSV changed"


def damage_line_21(d: Path) -> None:
    """An unterminated quote in the CSV's line 21 (frame 19): the rest reads as one field."""
    lines = (d / CSV).read_text().splitlines(keepends=True)
    lines[20] = lines[20].replace(",ok,", ',"ok,', 1)
    (d / CSV).write_text("".join(lines))
    snapshot(d)


def cut_in_a_shot(d: Path) -> None:
    """Keep the whole run's CSV as whole.csv; cut c.csv after a tracked row whose next frame is
    tracked too (a run killed in the middle of a shot)."""
    shutil.copyfile(d / CSV, d / "whole.csv")
    methods = [r["method"] for r in read_camera_csv(d / CSV)]
    stop = next(i for i in range(len(methods) // 2, len(methods) - 1)
                if methods[i] in TRACKED and methods[i + 1] in TRACKED)
    lines = (d / CSV).read_text().splitlines(keepends=True)
    (d / CSV).write_text("".join(lines[: 2 + stop]))


def workers_gone(within_s: float) -> Callable[[Path, Ran], str]:
    def check(d: Path, ran: Ran) -> str:
        return survivors(ran, d, within_s)
    return check


def streamed(d: Path, ran: Ran) -> str:
    """The killed run's CSV holds rows, fewer than a chunk's frames: they came frame by frame
    (a run that writes whole chunks only shows its first rows with a whole chunk); its workers
    are gone within 3 s."""
    n = data_rows(d / CSV)
    if not 0 < n < LONG_CHUNK:
        return (f"{n} rows when killed (at {ran.rows_at_stop} seen): the rows come with whole "
                "chunks, not frame by frame")
    return survivors(ran, d, 3.0)


NOISE = re.compile(r"moov atom|\[mov,mp4|OpenCV\(|VIDEOIO|\[[a-z0-9_,]+ @ 0x", re.IGNORECASE)


def quiet_stderr(d: Path, ran: Ran) -> str:
    noise = [line for line in ran.err.splitlines() if NOISE.search(line)]
    return f"stderr noise: {noise[0][:60]!r}" if noise else ""


# --- what the CSV must hold


def statuses(*want: tuple[str, str]) -> Callable[[list[dict[str, str]], Path], str]:
    """Rows of exactly these (file name, status), in order ('!ok': any status but ok)."""
    def check(rows: list[dict[str, str]], d: Path) -> str:
        got = [(Path(r["source"]).name, r["status"]) for r in rows]
        good = len(got) == len(want) and all(
            g[0] == w[0] and (g[1] != "ok" if w[1] == "!ok" else g[1] == w[1])
            for g, w in zip(got, want))
        return "" if good else f"rows {got}"
    return check


def frames_once(total: int | None, least: int = 1) -> Callable[[list[dict[str, str]], Path], str]:
    """Every frame 0..total-1 exactly once (total None: a prefix of at least ``least`` rows of
    distinct frames, short of the whole clip)."""
    def check(rows: list[dict[str, str]], d: Path) -> str:
        frames = sorted(int(r["frame"]) for r in rows if r["frame"].isdigit())
        if total is not None:
            return "" if frames == list(range(total)) else (
                f"{len(frames)} rows, {len(set(frames))} frames of {total}")
        if len(set(frames)) != len(rows) or not least <= len(rows) < CLIP_FRAMES:
            return f"{len(rows)} rows, {len(set(frames))} distinct frames"
        return ""
    return check


def truncated_last(rows: list[dict[str, str]], d: Path) -> str:
    frames = [int(r["frame"]) for r in rows]
    if not rows or rows[-1]["status"] != "truncated" or frames != list(range(len(rows))):
        return f"last status {rows[-1]['status'] if rows else None!r}, {len(rows)} rows"
    return "" if 5 < len(rows) < 95 else f"{len(rows)} rows of a 100-frame clip cut to 40 %"


def same_as_whole(rows: list[dict[str, str]], d: Path) -> str:
    """The resumed rows equal the uninterrupted run's (all but time_ms; floats to 1e-9)."""
    whole = read_camera_csv(d / "whole.csv")
    if [(r["source"], r["frame"]) for r in rows] != [(r["source"], r["frame"]) for r in whole]:
        return f"{len(rows)} rows, not the {len(whole)} frames of the whole run in order"
    for a, b in zip(rows, whole):
        for column, value in a.items():
            if column == "time_ms" or value == b[column]:
                continue
            try:
                same = math.isclose(float(value), float(b[column]), rel_tol=1e-9, abs_tol=1e-9)
            except (TypeError, ValueError):
                same = False
            if not same:
                return f"frame {a['frame']} {column}: {value} != {b[column]}"
    return ""


SMALL = {"time_s": 20.0, "mem_mb": 600.0}
CLIP_ROWS = frames_once(CLIP_FRAMES)

CASES = [
    Case("bomb_court", 1, "alias bomb as --court", build_bomb_court,
         [Step(["frame.png", "--court", "bomb.yaml"], 1,
               r"bomb\.yaml: not valid YAML")], None, **SMALL),
    Case("bomb_points", 1, "alias bomb as solve's points file", build_bomb_points,
         [Step(["solve", "bomb.yaml"], 1, r"bomb\.yaml: not valid YAML")], None, **SMALL),
    Case("huge_png", 2, "40000x30000 PNG, then a good frame", build_huge_png,
         [Step(["huge.png", "good.png"], 1, r"huge\.png: too_large")],
         statuses(("huge.png", "too_large"), ("good.png", "ok")), **SMALL),
    Case("sigterm_serial", 3, "SIGTERM a serial run after 3 rows", build_clip,
         [Step(["clip.mp4", "--no-track"], 143, "terminated", Stop(signal.SIGTERM, 3),
               check=workers_gone(5.0))], frames_once(None, 3)),
    Case("sigterm_workers", 3, "SIGTERM a --workers 2 run after a row", build_clip,
         [Step(["clip.mp4", "--no-track", "--workers", "2", "--chunk-frames", "12"], 143,
               "terminated", Stop(signal.SIGTERM, 1), check=workers_gone(5.0))],
         frames_once(None), slow=True),
    Case("sigkill_parent", 3, "SIGKILL the parent of --workers 2", build_clip,
         [Step(["clip.mp4", "--no-track", "--workers", "2", "--chunk-frames", "12", "--quiet"],
               -9, None, Stop(signal.SIGKILL, 1), check=workers_gone(3.0))],
         frames_once(None), slow=True),
    Case("resume_damaged", 4, "--resume on a quote in line 21; --repair", build_clip,
         [Step(["clip.mp4"], 0),
          Step(["clip.mp4", "--resume"], 1, r"line 21: a field runs over several lines",
               before=damage_line_21, check=unchanged),
          Step(["clip.mp4", "--resume", "--repair"], 0, r"--repair: dropped")], CLIP_ROWS),
    Case("cut_avi", 5, "MJPG AVI of 100 frames cut to 40 %", build_cut_avi,
         [Step(["cut.avi"], 1, r"cut\.avi: truncated")], truncated_last),
    Case("court_1e300", 6, "court keypoint at 1e300", court_file(SERVICE_T, '"{x}_service_t": '
                                                              "[1e300, 0]"),
         [Step(["frame.png", "--court", "court.yaml"], 1,
               r"field `keypoints\.\{x\}_service_t\[0\]`: expected a value within \+-1000")],
         None, **SMALL),
    Case("court_1e6", 6, "court keypoint at 1e6", court_file(SERVICE_T, '"{x}_service_t": '
                                                          "[sx, 1e6]"),
         [Step(["frame.png", "--court", "court.yaml"], 1,
               r"field `keypoints\.\{x\}_service_t\[1\]`: expected a value within \+-1000")],
         None, **SMALL),
    Case("court_below", 6, "net post top at z = -1", court_file(POST_TOP, '"{y}_net_post_top": '
                                                             "[0, post_y, -1]"),
         [Step(["frame.png", "--court", "court.yaml"], 1,
               r"field `objects\[0\]\.points\.\{y\}_net_post_top\.z`.*below the court's plane")],
         None, **SMALL),
    Case("court_twice", 6, "court keypoint given twice", court_file(SERVICE_T, SERVICE_T + "\n  "
                                                                 + SERVICE_T),
         [Step(["frame.png", "--court", "court.yaml"], 1,
               r"`\{x\}_service_t` is given twice")], None, **SMALL),
    Case("solve_true", 7, "solve: `true` as a coordinate", points_file("[1600, 900]",
                                                                     "[true, 0, 0]"),
         [Step(["solve", "points.yaml"], 1, r"points\[0\]\.world. must be three numbers")],
         None, **SMALL),
    Case("solve_size0", 7, "solve: image_size [0, 900]", points_file("[0, 900]", "[0, 0, 0]"),
         [Step(["solve", "points.yaml"], 1, r"`image_size` must be positive")], None, **SMALL),
    Case("solve_size_neg", 7, "solve: image_size [-1600, 900]",
         points_file("[-1600, 900]", "[0, 0, 0]"),
         [Step(["solve", "points.yaml"], 1, r"`image_size` must be positive")], None, **SMALL),
    Case("resume_same", 8, "tracked run cut mid-shot, --resume", build_clip,
         [Step(["clip.mp4"], 0), Step(["clip.mp4", "--resume"], 0, before=cut_in_a_shot)],
         same_as_whole),
    Case("no_overwrite", 10, "CSV exists, no --resume; --overwrite", build_two_frames,
         [Step(["a.png"], 0),
          Step(["b.png"], 1, r"--overwrite", before=snapshot, check=unchanged),
          Step(["b.png", "--overwrite"], 0)], statuses(("b.png", "ok"))),
    Case("no_moov", 10, "mp4 without its moov box", build_no_moov,
         [Step(["nomoov.mp4"], 1, r"nomoov\.mp4: \w+", check=quiet_stderr)],
         statuses(("nomoov.mp4", "!ok"))),
    Case("streaming", 9, f"SIGKILL --workers 2 on {LONG_FRAMES} frames; resume",
         build_long_clip,
         [Step(["long.mp4", "--workers", "2", "--chunk-frames", str(LONG_CHUNK), "--quiet"], -9,
               None, Stop(signal.SIGKILL, 10), check=streamed),
          Step(["long.mp4", "--workers", "2", "--chunk-frames", str(LONG_CHUNK), "--quiet",
                "--resume"], 0)], frames_once(LONG_FRAMES), time_s=120.0, slow=True),
]


# ---------------------------------------------------------------------------------------------
# Running a case


@dataclass
class Result:
    case: Case
    seconds: float = 0.0
    mb: float = 0.0
    rcs: list[int] = field(default_factory=list)
    traceback: bool = False
    messages: bool = True
    csv: str = ""
    fail: str = ""
    stops: list[str] = field(default_factory=list)  # "SIGTERM at 3 rows"


def run_case(case: Case, root: Path, shared: Shared) -> Result:
    d = root / case.name
    d.mkdir(parents=True, exist_ok=True)
    result = Result(case)
    case.build(d, shared)
    for k, step in enumerate(case.steps, start=1):
        if step.before is not None:
            step.before(d)
        args = step.args
        if args[0] != "solve":  # the CSV by its full path: the command line names the folder
            args = ["calibrate", "--csv", str(d / CSV), *(
                [] if "--court" in args else ["--court", "tennis"]), *args]
        ran = run_cli(args, d, f"run{k}", step.stop, 2 * case.time_s + 10, 2 * case.mem_mb)
        result.seconds += ran.seconds
        result.mb = max(result.mb, ran.mb)
        result.rcs.append(ran.rc)
        if step.stop is not None and ran.rows_at_stop is not None:
            result.stops.append(f"{signal.Signals(step.stop.sig).name} at {ran.rows_at_stop} rows")
        text = ran.out + ran.err
        result.traceback |= "Traceback" in text
        matched = step.message is None or re.search(step.message, text.replace("\n", " "))
        result.messages &= bool(matched)
        why = (_traceback(text) or ran.problem
               or (f"exit {ran.rc}, expected {step.rc}" if ran.rc != step.rc else "")
               or ("" if matched else f"no {step.message!r} in: {_last_line(text)!r}")
               or (step.check(d, ran) if step.check is not None else ""))
        reap(ran)
        if why:
            result.fail = f"run {k}: {why}" if len(case.steps) > 1 else why
            break
    result.csv = check_csv(case, d)
    if not result.fail and not result.csv.startswith(("valid", "none")):
        result.fail = f"csv: {result.csv}"
    if not result.fail and result.seconds > case.time_s:
        result.fail = f"{result.seconds:.1f} s > {case.time_s:.0f} s"
    if not result.fail and result.mb > case.mem_mb:
        result.fail = f"{result.mb:.0f} MB > {case.mem_mb:.0f} MB"
    return result


def _traceback(text: str) -> str:
    """'Traceback: <its exception line>' where the output holds one, else ''."""
    if "Traceback" not in text:
        return ""
    after = text[text.index("Traceback"):].splitlines()
    error = next((ln for ln in after[1:] if ln and not ln.startswith((" ", "\t"))), "")
    return f"Traceback: {error[:90]}"


def _last_line(text: str) -> str:
    lines = [ln for ln in text.splitlines() if ln.strip()]
    return lines[-1][:70] if lines else ""


def check_csv(case: Case, d: Path) -> str:
    """'valid' / 'none' where that is what the case wants, else what is wrong."""
    path = d / CSV
    if case.rows is None:
        return "none" if not path.exists() else "written, though the run must stop first"
    if not path.exists():
        return "no CSV"
    try:
        rows = read_camera_csv(path)
        damaged = damaged_rows(path)
    except ValueError as exc:
        return f"unreadable: {str(exc)[-60:]}"
    if damaged:
        return f"damaged line {damaged[0][0]}: {damaged[0][1]}"
    return case.rows(rows, d) or f"valid, {len(rows)} rows"


def print_table(results: list[Result]) -> None:
    head = ("case", "item", "what", "time s", "MB", "rc", "want", "tb", "msg", "csv", "result")
    body = [(r.case.name, str(r.case.item), r.case.what, f"{r.seconds:.1f}", f"{r.mb:.0f}",
             ",".join(map(str, r.rcs)), ",".join(str(s.rc) for s in r.case.steps),
             "FOUND" if r.traceback else "none", "yes" if r.messages else "no",
             r.csv if r.csv.startswith(("valid", "none")) else "bad",
             (f"FAIL: {r.fail}" if r.fail else "ok")
             + (f" ({', '.join(r.stops)})" if r.stops and not r.fail else "")) for r in results]
    widths = [max(len(row[i]) for row in (head, *body)) for i in range(len(head) - 1)]
    right = {3, 4}
    for row in (head, *body):
        cells = [c.rjust(w) if i in right else c.ljust(w)
                 for i, (c, w) in enumerate(zip(row, widths))]
        print("  ".join([*cells, row[-1]]))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="skip the slow (multi-worker kill) "
                        "cases")
    parser.add_argument("--only", nargs="+", metavar="NAME", default=None,
                        help="cases by name, glob or issue item")
    parser.add_argument("--keep", type=Path, default=None, metavar="DIR",
                        help="build in DIR and keep it")
    args = parser.parse_args()
    cases = [c for c in CASES if (not args.quick or not c.slow) and (
        args.only is None or any(fnmatch.fnmatch(c.name, n) or n == str(c.item)
                                 for n in args.only))]
    if not cases:
        parser.error("no case selected")
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="fivepoint_robustness_") as tmp:
        root = Path(tmp) if args.keep is None else args.keep.resolve()
        shared = Shared(root / "shared")
        results = []
        for case in cases:
            print(f"{case.name} ...", file=sys.stderr, flush=True)
            results.append(run_case(case, root, shared))
        print_table(results)
    failed = [r for r in results if r.fail]
    print(f"\n{len(results) - len(failed)} of {len(results)} cases ok, "
          f"{time.monotonic() - t0:.0f} s in all (renders included)"
          + ("" if args.keep is None else f"; inputs and outputs kept in {root}"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
