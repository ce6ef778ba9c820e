"""The command line: exit codes, output, clear errors without tracebacks."""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from fivepoint_sports.cli import app
from fivepoint_sports.lab.paper_simulation import paper_camera, paper_points
from fivepoint_sports.outputs.camera_csv import read_camera_csv

runner = CliRunner(env={"COLUMNS": "200"})


@pytest.fixture
def points_file(tmp_path: Path) -> Path:
    cam = paper_camera()
    _, cube = paper_points()
    x = cam.project(cube)
    doc = {"image_size": [1600, 900],
           "points": [{"name": n, "image": u.tolist(), "world": X.tolist()}
                      for n, u, X in zip("ABCDEFGH", x, cube)]}
    path = tmp_path / "points.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_solve_prints_the_camera(points_file: Path) -> None:
    result = runner.invoke(app, ["solve", str(points_file)])
    assert result.exit_code == 0, result.output
    assert "1200.00" in result.output and "-135.000" in result.output
    assert "reprojection RMS" in result.output


def test_solve_json(points_file: Path) -> None:
    result = runner.invoke(app, ["solve", str(points_file), "--json"])
    assert result.exit_code == 0
    doc = json.loads(result.output)
    assert doc["focal_px"] == pytest.approx(1200.0)
    np.testing.assert_allclose(doc["centre"], [2.0, 3.0, 1.8], atol=1e-9)
    assert doc["method"] in ("five_point", "dlt3d", "homography")
    assert doc["n_points"] == 8


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("points: [", "not valid YAML"),  # broken YAML
        ("a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(  # a "billion laughs"
            f"{b}: &{b} [{', '.join([f'*{a}'] * 10)}]\n" for a, b in zip("abcdefg", "bcdefgh"))
         + "points: *h\nimage_size: *h\n", "aliases expand it past"),
        ("[1, 2]", "expected a mapping"),  # not a mapping
        ("points: []\nimage_size: [1600, 900]", "`points` must be a list"),  # no points
        ("points: [{image: [1, 2], world: [0, 0, 0]}]", "image_size"),  # no image size
        ("image_size: [1600, 900]\npoints: [{image: [1, 2]}]", r"points\[0\]"),  # no world
        ("image_size: [1600, 900]\npoints: [{image: [1, x], world: [0, 0, 0]}]", "two numbers"),
        # a boolean is no coordinate; a size is positive; nothing is beyond a court
        ("image_size: [1600, 900]\npoints: [{image: [1, 2], world: [true, 0, 0]}]",
         r"points\[0\]\.world. must be three numbers"),
        ("image_size: [0, 900]\npoints: [{image: [1, 2], world: [0, 0, 0]}]",
         "`image_size` must be positive"),
        ("image_size: [-1600, 900]\npoints: [{image: [1, 2], world: [0, 0, 0]}]",
         "`image_size` must be positive"),
        ("image_size: [1600, 900]\npoints: [{image: [1, 2], world: [1e300, 0, 0]}]",
         r"within \+-1000"),
        ("image_size: [1600, 900]\npoints: [{image: [1, 2], world: [1e6, 0, 0]}]",
         r"within \+-1000"),
        ("image_size: [1600, 900]\npoints:\n" + "".join(
            f"  - {{image: [{i}, {i}], world: [{i}, 0, 0]}}\n" for i in range(5)), "collinear"),
    ],
)
def test_solve_bad_files_fail_cleanly(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(content)
    result = runner.invoke(app, ["solve", str(path)])
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert re.search(message, result.output), result.output


def test_solve_missing_file() -> None:
    result = runner.invoke(app, ["solve", "/nonexistent/points.yaml"])
    assert result.exit_code == 2
    assert "Invalid value" in result.output


def test_simulate_small(tmp_path: Path) -> None:
    result = runner.invoke(app, ["simulate", "--trials", "5", "--seed", "1"])
    assert result.exit_code == 0, result.output
    for method in ("5P-calib", "5P-calib+BA", "3D-calib", "3D-calib+BA"):
        assert method in result.output
    assert "against the paper" in result.output


def test_simulate_fig18_and_plot(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    plot = tmp_path / "fig.png"
    result = runner.invoke(app, ["simulate", "--trials", "3", "--experiment", "fig18",
                                 "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    assert "noise on E only" in result.output
    assert (tmp_path / "fig_E.png").stat().st_size > 1000


def test_simulate_unknown_experiment() -> None:
    result = runner.invoke(app, ["simulate", "--experiment", "fig99"])
    assert result.exit_code == 1 and "unknown experiment" in result.output


def _named_points_file(tmp_path: Path, court: str = "tennis", extra: dict | None = None) -> Path:
    from fivepoint_sports import Camera, load_court

    c = load_court(court)
    cam = Camera.look_at([-27.0, 1.3, 9.5], [-3.0, 0.4, 0.0], 1850.0, [640.0, 360.0], 1.2)
    names = [n for n in c.keypoints if "near" in n or "far" in n]
    uv = cam.project(c.keypoint_array(names))
    doc = {"court": court, "image_size": [1280, 720],
           "points": {n: p.tolist() for n, p in zip(names, uv) if 0 < p[0] < 1280 and
                      0 < p[1] < 720}}
    doc.update(extra or {})
    path = tmp_path / "named.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_solve_named_court_points(tmp_path: Path) -> None:
    result = runner.invoke(app, ["solve", str(_named_points_file(tmp_path)), "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    assert doc["focal_px"] == pytest.approx(1850.0, rel=1e-6)
    np.testing.assert_allclose(doc["centre"], [-27.0, 1.3, 9.5], atol=1e-5)


def test_solve_unknown_keypoint_lists_close_matches(tmp_path: Path) -> None:
    path = _named_points_file(tmp_path)
    doc = yaml.safe_load(path.read_text())
    doc["points"]["near_net_post_tops"] = [1.0, 2.0]
    path.write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["solve", str(path)])
    assert result.exit_code == 1
    assert "no keypoint 'near_net_post_tops'" in result.output
    assert "near_net_post_top" in result.output  # the close match


def test_solve_named_points_need_a_court(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("image_size: [1280, 720]\npoints: {a: [1, 2]}\n")
    result = runner.invoke(app, ["solve", str(path)])
    assert result.exit_code == 1 and "need `court: NAME`" in result.output
    # --court supplies it (and then the name is unknown)
    result = runner.invoke(app, ["solve", str(path), "--court", "tennis"])
    assert result.exit_code == 1 and "no keypoint 'a'" in result.output


def test_courts_lists_and_shows(tmp_path: Path) -> None:
    result = runner.invoke(app, ["courts"])
    assert result.exit_code == 0
    for name in ("soccer", "tennis", "volleyball", "badminton", "basketball", "basketball_nba"):
        assert name in result.output
    result = runner.invoke(app, ["courts", "tennis", "--image", str(tmp_path / "t.png")])
    assert result.exit_code == 0, result.output
    assert "near_net_post_top" in result.output and "-11.835" in result.output
    assert (tmp_path / "t.png").stat().st_size > 10_000


def test_courts_unknown_and_malformed(tmp_path: Path) -> None:
    result = runner.invoke(app, ["courts", "tenis"])
    assert result.exit_code == 1 and "tennis" in result.output and "Traceback" not in result.output
    bad = tmp_path / "futsal.yaml"
    bad.write_text("name: futsal\nextent: {length: 40, width: wide}\n")
    result = runner.invoke(app, ["courts", str(bad)])
    assert result.exit_code == 1
    assert "futsal.yaml" in result.output and "description" in result.output


SAMPLE_FRAME = Path(__file__).resolve().parents[2] / "samples" / "soccer_frame.jpg"


@pytest.mark.parametrize(
    ("option", "message"),
    [
        (["--csv", "{missing}/c.csv"], "--csv: the folder"),
        (["--csv", "{tmp}/c.csv", "--rrd", "{missing}/c.rrd"], "--rrd: the folder"),
        (["--csv", "{tmp}/c.csv", "--debug-dir", "{file}/debug"], "--debug-dir: cannot create"),
        (["--csv", "{file}", "--resume"], "--resume: "),
    ],
)
def test_calibrate_bad_outputs_fail_before_any_work(tmp_path: Path, option: list[str],
                                                     message: str) -> None:
    other = tmp_path / "other.csv"  # another tool's CSV: never appended to
    other.write_text("name,score\nx,1\n")
    args = [a.format(missing=tmp_path / "no_such_folder", tmp=tmp_path, file=other)
            for a in option]
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", *args])
    assert result.exit_code == 1, result.output
    assert message in result.output and "Traceback" not in result.output
    assert other.read_text() == "name,score\nx,1\n"
    assert not (tmp_path / "c.csv").exists()  # failed before any frame


def test_simulate_plot_into_a_missing_folder_fails_first(tmp_path: Path) -> None:
    result = runner.invoke(app, ["simulate", "--trials", "100000", "--plot",
                                 str(tmp_path / "nowhere" / "fig.png")])
    assert result.exit_code == 1 and "--plot: the folder" in result.output  # no 100000 trials


def test_an_input_with_no_frames_gets_a_row_and_a_failing_exit(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "notes.txt").write_text("no images here")
    out = tmp_path / "c.csv"
    nothing = str(tmp_path / "nothing*.jpg")  # a glob that matches nothing
    result = runner.invoke(app, ["calibrate", str(tmp_path / "empty"), nothing,
                                 str(SAMPLE_FRAME), "--court", "soccer", "--csv", str(out)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    rows = {Path(r["source"]).name: r["status"] for r in read_camera_csv(out)}
    assert rows == {"empty": "no_images", "nothing*.jpg": "missing", "soccer_frame.jpg": "ok"}


@pytest.mark.parametrize("value", ["1,x", "640", "1,2,3", "nan,360"])
def test_calibrate_bad_principal_point(tmp_path: Path, value: str) -> None:
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv",
                                 str(tmp_path / "c.csv"), "--principal-point", value])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "--principal-point must be two numbers" in result.output


def test_debug_sheets_may_not_go_where_the_inputs_are(tmp_path: Path) -> None:
    frame = tmp_path / "soccer_frame.jpg"
    frame.write_bytes(SAMPLE_FRAME.read_bytes())
    result = runner.invoke(app, ["calibrate", str(frame), "--court", "soccer", "--csv",
                                 str(tmp_path / "c.csv"), "--debug-dir", str(tmp_path)])
    assert result.exit_code == 1 and "holds inputs" in result.output
    assert frame.read_bytes() == SAMPLE_FRAME.read_bytes() and not (tmp_path / "c.csv").exists()


def test_a_write_failing_mid_run_keeps_the_rows_done(tmp_path: Path) -> None:
    debug = tmp_path / "d"
    (debug / "soccer_frame.jpg").mkdir(parents=True)  # where the picture goes: cannot write it
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), str(SAMPLE_FRAME), "--court",
                                 "soccer", "--csv", str(out), "--debug-dir", str(debug)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "cannot write the debug sheet" in result.output
    assert "--resume goes on" in result.output
    rows = read_camera_csv(out)
    assert len(rows) == 1 and rows[0]["status"] == "ok"  # the row is written before the picture


def test_calibrate_doubts_a_court_of_another_sport(tmp_path: Path) -> None:
    # the tennis sample calibrated as soccer: a soccer camera fits its lines, less surely than
    # the tennis court does
    tennis = SAMPLE_FRAME.parent / "tennis_frame.jpg"
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(tennis), "--court", "soccer", "--csv",
                                 str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    (row,) = read_camera_csv(out)
    assert row["status"] == "uncertain" and row["focal_px"]  # the camera kept, not trusted
    assert "1 frame(s) fit the tennis court better than the one given" in result.output
    assert "--court tennis?" in result.output


def test_resume_tries_an_input_again_that_was_missing(tmp_path: Path) -> None:
    later = tmp_path / "later.jpg"
    out = tmp_path / "c.csv"
    args = ["calibrate", str(SAMPLE_FRAME), str(later), "--court", "soccer", "--csv", str(out)]
    assert runner.invoke(app, args).exit_code == 1  # later.jpg: missing
    later.write_bytes(SAMPLE_FRAME.read_bytes())
    result = runner.invoke(app, [*args, "--resume"])
    assert result.exit_code == 0, result.output
    rows = [(Path(r["source"]).name, r["status"]) for r in read_camera_csv(out)]
    # the frame done stays done; the missing one is calibrated, its new row after the old
    assert rows == [("soccer_frame.jpg", "ok"), ("later.jpg", "missing"), ("later.jpg", "ok")]


def test_a_glob_that_matches_a_folder_opens_it(tmp_path: Path) -> None:
    (tmp_path / "shots1").mkdir()
    (tmp_path / "shots1" / "a.jpg").write_bytes(SAMPLE_FRAME.read_bytes())
    (tmp_path / "shots2").mkdir()
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(tmp_path / "shots*"), "--court", "soccer",
                                 "--csv", str(out)])
    assert result.exit_code == 1  # shots2 holds no image
    rows = {Path(r["source"]).name: r["status"] for r in read_camera_csv(out)}
    assert rows == {"a.jpg": "ok", "shots2": "no_images"}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["calibrate", "{input}", "--court", "soccer", "--csv", "{input}"],
         "--csv: '{input}' is one of the inputs"),
        (["calibrate", "{input}", "--court", "soccer", "--csv", "{tmp}/c.csv", "--rrd",
          "{input}"], "--rrd: '{input}' is one of the inputs"),
        (["calibrate", "{input}", "--court", "soccer", "--csv", "{tmp}/c.csv", "--rrd",
          "{tmp}/c.csv"], "--rrd and --csv are the same file"),
        (["calibrate", "{input}", "--court", "soccer", "--csv", "{input}/c.csv"],
         "--csv: '{input}' is not a folder"),
        (["courts", "soccer", "--image", "{tmp}/court.txt"], "--image: '{tmp}/court.txt' must end"),
        (["courts", "--image", "{tmp}/court.png"], "--image needs a court NAME"),
        (["simulate", "--trials", "100000", "--plot", "{tmp}/fig.txt"], "--plot: "),
    ],
)
def test_outputs_that_cannot_be_written_fail_first(tmp_path: Path, args: list[str],
                                                   message: str) -> None:
    frame = tmp_path / "frame.jpg"
    frame.write_bytes(SAMPLE_FRAME.read_bytes())
    fill = {"input": frame, "tmp": tmp_path}
    result = runner.invoke(app, [a.format(**fill) for a in args])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert message.format(**fill) in result.output.replace("\n", "")
    assert frame.read_bytes() == SAMPLE_FRAME.read_bytes()  # the input is untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frame.jpg"]  # nothing written


def test_names_are_printed_as_they_are(tmp_path: Path) -> None:
    result = runner.invoke(app, ["calibrate", str(tmp_path / "clip:fire:.jpg"), "--court",
                                 "soccer", "--csv", str(tmp_path / "c.csv")])
    assert result.exit_code == 1 and "clip:fire:.jpg: missing" in result.output


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize(("option", "message"), [("--csv", "--csv: cannot write '/proc/c.csv'"),
                                                 ("--rrd", "--rrd: ")])
def test_an_output_the_system_refuses_fails_cleanly(tmp_path: Path, option: str,
                                                    message: str) -> None:
    # /proc exists, but no file can be made in it, whoever runs the tests
    args = {"--csv": ["--csv", "/proc/c.csv"],
            "--rrd": ["--csv", str(tmp_path / "c.csv"), "--rrd", "/proc/c.rrd"]}[option]
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", *args])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert message in result.output


def test_messages_name_the_user_s_file_and_options(tmp_path: Path) -> None:
    binary = tmp_path / "points.yaml"
    binary.write_bytes(b"\x87\xff\x00" * 50)
    params = tmp_path / "params.yaml"
    params.write_text("court: soccer\nimage_size: [1280, 720]\n"
                      "court_parameters: {length: wide}\npoints: {centre_spot: [1, 2]}\n")
    folder = tmp_path / "futsal.yaml"
    folder.mkdir()
    for args, message in (
            (["solve", str(binary)], "points.yaml: not a text file"),
            (["solve", str(params)], "params.yaml: `court_parameters` do not fit 'soccer'"),
            (["courts", str(folder)], "futsal.yaml: a folder, not a court file"),
            (["render", "soccer", "--out", str(tmp_path / "r.mp4"), "--frames", "0"],
             "--frames must be an integer >= 1"),
            (["render", "soccer", "--out", str(tmp_path / "r.mp4"), "--size", "10x10"],
             "--size width must be between 64 and 4096 px")):
        result = runner.invoke(app, args)
        assert result.exit_code == 1 and "Traceback" not in result.output, args
        assert message in result.output.replace("\n", ""), (args, result.output)


def test_a_file_named_twice_is_calibrated_once(tmp_path: Path) -> None:
    frame = tmp_path / "a.jpg"
    frame.write_bytes(SAMPLE_FRAME.read_bytes())
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["calibrate", str(tmp_path / "*.jpg"), str(frame),
                                 str(tmp_path), "--court", "soccer", "--csv", str(out)])
    assert result.exit_code == 0, result.output
    assert [Path(r["source"]).name for r in read_camera_csv(out)] == ["a.jpg"]


def test_resume_on_an_older_csv_says_which_columns_the_new_rows_lack(tmp_path: Path) -> None:
    from fivepoint_sports.outputs.camera_csv import CSV_COLUMNS

    out = tmp_path / "c.csv"
    out.write_text(",".join([*CSV_COLUMNS, "method"]) + "\n")  # an older version's header
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv",
                                 str(out), "--resume"])
    assert result.exit_code == 0, result.output
    assert "has no column matched_fraction, time_ms, std_focal_px" in result.output
    assert read_camera_csv(out)[0]["method"] == "five_point"


def test_render_paints_a_hard_floor_on_request(tmp_path: Path) -> None:
    # the same clip with --hard-floor: the same truth, other floor pixels
    clips = {}
    for name, extra in (("plain", []), ("hard", ["--hard-floor"])):
        out = tmp_path / f"{name}.mp4"
        result = runner.invoke(app, ["render", "basketball", "--out", str(out), "--frames", "2",
                                     "--size", "320x180", "--seed", "3", *extra])
        assert result.exit_code == 0, result.output
        clips[name] = out
    truth = [out.with_name(out.stem + "_truth.csv").read_text().replace(out.name, "clip")
             for out in clips.values()]
    assert truth[0] == truth[1]
    frames = [cv2.VideoCapture(str(out)).read()[1].astype(float) for out in clips.values()]
    assert np.abs(frames[0] - frames[1]).mean() > 3.0


def test_resume_refuses_a_csv_damaged_in_the_middle_and_repair_keeps_its_whole_rows(
        tmp_path: Path) -> None:
    frames = tmp_path / "frames"
    frames.mkdir()
    for i in range(5):
        (frames / f"f{i}.jpg").write_bytes(SAMPLE_FRAME.read_bytes())
    out = tmp_path / "c.csv"
    args = ["calibrate", str(frames), "--court", "soccer", "--csv", str(out), "--no-track",
            "--quiet"]
    assert runner.invoke(app, args).exit_code == 0
    lines = out.read_text().splitlines(keepends=True)
    # an unterminated quote in the third row: a CSV parser reads the rest as one field
    lines[3] = lines[3].replace(",ok,", ',"ok,', 1)
    out.write_text("".join(lines))
    result = runner.invoke(app, [*args, "--resume"])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert re.search(r"line 4: a field runs over several lines", result.output), result.output
    assert out.read_text() == "".join(lines)  # nothing appended to a file no parser reads
    result = runner.invoke(app, [*args, "--resume", "--repair"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "c.csv.damaged").read_text() == "".join(lines)
    rows = list(csv.DictReader(out.open()))
    assert sorted(Path(r["source"]).name for r in rows) == [f"f{i}.jpg" for i in range(5)]
    assert all(r["status"] == "ok" and r["h33"] for r in rows)
    result = runner.invoke(app, [*args[:-1], "--repair"])
    assert result.exit_code == 1 and "--repair goes with --resume" in result.output


def test_an_existing_csv_is_kept_unless_the_run_is_told_what_to_do_with_it(
        tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    out.write_text("what an earlier run wrote\n")
    args = ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv", str(out), "--quiet"]
    result = runner.invoke(app, args)
    assert result.exit_code == 1 and "--overwrite replaces it" in result.output
    assert out.read_text() == "what an earlier run wrote\n"
    result = runner.invoke(app, [*args, "--resume", "--overwrite"])
    assert result.exit_code == 1 and "give one" in result.output
    result = runner.invoke(app, [*args, "--overwrite"])
    assert result.exit_code == 0, result.output
    assert [r["status"] for r in read_camera_csv(out)] == ["ok"]
    out.write_text("")  # an empty file holds nothing to keep
    assert runner.invoke(app, args).exit_code == 0


def test_a_damaged_video_gives_our_message_only(tmp_path: Path) -> None:
    clip = tmp_path / "clip.mp4"
    writer = cv2.VideoWriter(str(clip), cv2.VideoWriter_fourcc(*"mp4v"), 25, (320, 180))
    for i in range(20):
        writer.write(np.full((180, 320, 3), 10 * i, np.uint8))
    writer.release()
    data = clip.read_bytes()
    clip.write_bytes(data[:data.find(b"moov") - 4])  # the index gone: "moov atom not found"
    out = tmp_path / "c.csv"
    # FFmpeg writes to the process's stderr itself: a subprocess sees what a user sees
    done = subprocess.run([sys.executable, "-m", "fivepoint_sports.cli", "calibrate", str(clip),
                           "--court", "tennis", "--csv", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "COLUMNS": "500"})
    assert done.returncode == 1
    assert done.stderr.strip().splitlines() == [f"{clip}: unreadable"], done.stderr
    assert [r["status"] for r in read_camera_csv(out)] == ["unreadable"]


def test_a_warning_of_the_tool_is_one_line_of_its_own(tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    done = subprocess.run([sys.executable, "-m", "fivepoint_sports.cli", "calibrate",
                           str(SAMPLE_FRAME), "--court", "soccer", "--csv", str(out), "--rrd",
                           str(tmp_path / "c.rrd"), "--spawn", "--quiet"],
                          capture_output=True, text=True, timeout=120,
                          env={**env, "COLUMNS": "500", "PATH": ""})
    assert done.returncode == 0, done.stderr
    assert done.stderr.strip().splitlines() == [
        f"warning: rerun: cannot spawn a viewer (the `rerun` command is not on PATH); "
        f"recording to {tmp_path / 'c.rrd'} only"], done.stderr


def test_a_camera_under_the_minimum_confidence_is_uncertain_and_kept(tmp_path: Path) -> None:
    out, rrd = tmp_path / "c.csv", tmp_path / "c.rrd"
    result = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv",
                                 str(out), "--rrd", str(rrd), "--min-confidence", "1"])
    assert result.exit_code == 0, result.output
    assert "uncertain: 1" in result.output
    row = read_camera_csv(out)[0]
    assert row["status"] == "uncertain"
    assert float(row["focal_px"]) > 0 and float(row["h33"]) == 1.0  # the camera is kept
    assert 0.97 < float(row["confidence"]) < 1.0
    assert rrd.stat().st_size > 0
    sure = tmp_path / "d.csv"
    assert runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv",
                               str(sure)]).exit_code == 0
    assert read_camera_csv(sure)[0]["status"] == "ok"
    bad = runner.invoke(app, ["calibrate", str(SAMPLE_FRAME), "--court", "soccer", "--csv",
                              str(tmp_path / "e.csv"), "--min-confidence", "2"])
    assert bad.exit_code == 2 and "Traceback" not in bad.output
