"""The per-frame camera CSV."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from fivepoint_sports.lab.paper_simulation import paper_camera
from fivepoint_sports.outputs.camera_csv import (
    CSV_COLUMNS,
    RUN_COLUMNS,
    CameraCsvWriter,
    camera_from_row,
    done_frames,
    read_camera_csv,
)

CAM = paper_camera()


def test_columns_rows_and_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "cams.csv"
    with CameraCsvWriter(path, extra_columns=["method"]) as out:
        out.write(source="clip.mp4", frame=3, time_s=0.12, camera=CAM, n_points=5,
                  reproj_rms_px=0.25, method="five_point")
        # flushed as it goes: a reader sees the row while the writer is still open
        assert len(read_camera_csv(path)) == 1
        out.write(source="bad.jpg", frame=0, status="unreadable", method="none")
    with open(path, newline="") as fh:
        header = next(csv.reader(fh))
    assert header == [*CSV_COLUMNS, "method"]
    ok, bad = read_camera_csv(path)
    assert ok["status"] == "ok" and ok["method"] == "five_point" and ok["n_points"] == "5"
    assert all(bad[c] == "" for c in CSV_COLUMNS[4:])  # numeric fields empty when not ok
    cam = camera_from_row(ok)
    np.testing.assert_allclose(cam.project([[0.5, 0.5, 0.0]]), CAM.project([[0.5, 0.5, 0.0]]),
                               atol=1e-9)
    H = np.array([float(ok[f"h{r}{c}"]) for r in (1, 2, 3) for c in (1, 2, 3)]).reshape(3, 3)
    g = H @ [0.5, 0.5, 1.0]
    np.testing.assert_allclose(g[:2] / g[2], CAM.project([[0.5, 0.5, 0.0]])[0], atol=1e-9)
    assert H[2, 2] == pytest.approx(1.0) and g[2] > 0
    assert camera_from_row(bad) is None


def test_append_keeps_the_rows_and_writes_no_second_header(tmp_path: Path) -> None:
    path = tmp_path / "cams.csv"
    with CameraCsvWriter(path) as out:
        out.write(source="a", frame=0, camera=CAM)
    with CameraCsvWriter(path, append=True) as out:
        out.write(source="a", frame=1, camera=CAM)
    rows = read_camera_csv(path)
    assert [r["frame"] for r in rows] == ["0", "1"]


def test_writer_outside_a_with_block_refuses() -> None:
    with pytest.raises(RuntimeError, match="context manager"):
        CameraCsvWriter("unused.csv").write(source="a", frame=0)


def test_appending_keeps_the_file_s_own_columns(tmp_path: Path) -> None:
    # a run resumed on a CSV an earlier version wrote, with fewer extra columns: the new rows
    # follow the file's header (what it has no column for is left out)
    path = tmp_path / "cams.csv"
    with CameraCsvWriter(path, extra_columns=["method"]) as out:
        out.write(source="a.jpg", frame=0, camera=CAM, method="homography")
    with CameraCsvWriter(path, extra_columns=["method", "std_focal_px"], append=True) as out:
        out.write(source="b.jpg", frame=0, camera=CAM, method="five_point", std_focal_px=3.5)
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == [*CSV_COLUMNS, "method"] and all(len(r) == len(rows[0]) for r in rows)
    assert read_camera_csv(path)[1]["method"] == "five_point"


def test_appending_to_a_file_killed_in_its_header_starts_it_afresh(tmp_path: Path) -> None:
    path = tmp_path / "cams.csv"
    path.write_text("source,frame,ti")  # half a header, no row
    with CameraCsvWriter(path, extra_columns=["method"], append=True) as out:
        out.write(source="a.jpg", frame=0, camera=CAM, method="homography")
    rows = read_camera_csv(path)
    assert len(rows) == 1 and rows[0]["method"] == "homography"


def test_another_tool_s_csv_is_neither_appended_to_nor_read(tmp_path: Path) -> None:
    path = tmp_path / "other.csv"
    path.write_text("name,score\nx,1\n")
    with pytest.raises(ValueError, match="not a camera CSV: its header has no source, frame"):
        with CameraCsvWriter(path, append=True):
            pass
    assert path.read_text() == "name,score\nx,1\n"  # untouched
    with pytest.raises(ValueError, match=r"other.csv: not a camera CSV.*\(and 20 more\)"):
        read_camera_csv(path)
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    assert read_camera_csv(empty) == []


@pytest.mark.parametrize("content", ["name,score\nx,1\ny,2", "name,score", "\xff\xfe,\n"])
def test_another_tool_s_file_is_refused_before_it_is_touched(tmp_path: Path,
                                                             content: str) -> None:
    path = tmp_path / "other.csv"
    path.write_bytes(content.encode("latin-1"))
    with pytest.raises(ValueError, match="other.csv: not a camera CSV"):
        with CameraCsvWriter(path, append=True):
            pass
    assert path.read_bytes() == content.encode("latin-1")


def test_reading_names_the_file_for_what_is_no_csv_and_takes_a_bom(tmp_path: Path) -> None:
    path = tmp_path / "cams.csv"
    with CameraCsvWriter(path) as out:
        out.write(source="a.jpg", frame=0, camera=CAM)
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())  # as a spreadsheet saves it
    assert read_camera_csv(bom)[0]["source"] == "a.jpg"
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xd8\xff\xe0" * 10)
    with pytest.raises(ValueError, match="binary.csv: .*codec can't decode"):
        read_camera_csv(binary)
    huge = tmp_path / "huge.csv"
    huge.write_text(",".join(CSV_COLUMNS) + "\n" + "x" * 200_000 + "\n")
    with pytest.raises(ValueError, match="huge.csv: field larger than field limit"):
        read_camera_csv(huge)


def test_a_resumed_run_skips_exactly_the_whole_rows_of_frames_read(tmp_path: Path) -> None:
    path = tmp_path / "cams.csv"
    with CameraCsvWriter(path, extra_columns=RUN_COLUMNS) as out:
        out.write(source="a.mp4", frame=0, camera=CAM, method="homography", time_ms=5.0)
        out.write(source="a.mp4", frame=1, status="no_fit", time_ms=5.0)  # read, not fitted
        out.write(source="gone.mp4", frame=0, status="missing")  # tried again
        out.write(source="b.jpg", frame=0, status="unreadable")  # tried again
    with open(path, "a") as fh:
        fh.write("a.mp4,2,0.08,ok,2000.0")  # a killed run's half row
    assert done_frames(path) == {("a.mp4", 0), ("a.mp4", 1)}
    (tmp_path / "other.csv").write_text("x,y\n1,2\n")
    with pytest.raises(ValueError, match="other.csv: not a camera CSV"):
        done_frames(tmp_path / "other.csv")
