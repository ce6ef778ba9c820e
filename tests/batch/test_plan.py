"""Chunks of a video begin at its shot cuts: a chunked or parallel run gives the rows of the
clip calibrated whole."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fivepoint_sports import load_court
from fivepoint_sports.batch.plan import plan_chunks
from fivepoint_sports.batch.run import RunOptions, between_cuts, chunk_records
from fivepoint_sports.batch.sources import Frame
from fivepoint_sports.outputs.camera_csv import record_fields
from fivepoint_sports.synth.clip import render_clip


def _stills(levels: list[int]) -> list[Frame]:
    """Frames of flat grey levels: a cut wherever the level jumps (by more than 16)."""
    return [Frame("v.mp4", i, None, np.full((72, 128, 3), g, np.uint8))
            for i, g in enumerate(levels)]


LEVELS = [10] * 5 + [100] * 7 + [200] * 3 + [30] * 5  # cuts before frames 5, 12 and 15


@pytest.mark.parametrize("start, stop, expected", [
    (0, 6, range(0, 12)),     # runs on to the first cut at or after its end
    (6, 12, []),              # its first cut is the next chunk's start
    (6, 13, range(12, 15)),   # begins at the first cut at or after its start
    (12, 14, range(12, 15)),  # a cut at its start: begins there
    (13, 14, []),             # no cut within it: the chunk before has its frames
    (13, None, range(15, 20)),
    (0, None, range(0, 20)),
])
def test_a_chunk_runs_from_cut_to_cut(start: int, stop: int | None, expected: range) -> None:
    frames = _stills(LEVELS)[max(start - 1, 0):]
    assert [f.index for f in between_cuts(iter(frames), start, stop)] == list(expected)


def test_the_chunks_partition_the_clip_at_its_cuts() -> None:
    frames = _stills(LEVELS)
    for step in (1, 2, 3, 6, 7):
        bounds = [(s, s + step if s + step < 20 else None) for s in range(0, 20, step)]
        got = [f.index for s, e in bounds
               for f in between_cuts(iter(frames[max(s - 1, 0):]), s, e)]
        assert got == list(range(20)), step


@pytest.fixture(scope="module")
def clip(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Shots of 2-6 s at 5 frames a second: cuts at frames 22 and 29."""
    path = tmp_path_factory.mktemp("cuts") / "cuts.mp4"
    render_clip("tennis", path, frames=40, seed=3, size=(640, 360), fps=5)
    return path


def _rows(clip: Path, step: int | None) -> list[dict]:
    court, rows = load_court("tennis"), []
    for chunk in plan_chunks([str(clip)], step):
        for record, _ in chunk_records(chunk, court, RunOptions()):
            row = record_fields(record)
            row.pop("time_ms")
            camera = row.pop("camera")
            rows.append({**row, "camera": camera and camera.to_dict()})
    return rows


def test_a_chunked_clip_gives_the_rows_of_the_whole(clip: Path) -> None:
    whole = _rows(clip, None)
    assert len(whole) == 40
    for step in (7, 20):
        chunks = plan_chunks([str(clip)], step)
        assert all(c.at_cuts for c in chunks) and len(chunks) == -(-40 // step)
        assert _rows(clip, step) == whole, step


def test_a_chunked_folder_of_frames_gives_the_rows_of_the_whole(clip: Path, tmp_path: Path
                                                                 ) -> None:
    # the clip's frames as stills of one folder: its chunks move to the cuts as a video's do
    import cv2

    from fivepoint_sports.batch.sources import read_frames

    folder = tmp_path / "frames"
    folder.mkdir()
    for frame in read_frames(str(clip)):
        cv2.imwrite(str(folder / f"f{frame.index}.png"), frame.image)
    whole = _rows(folder, None)
    assert len(whole) == 40 and [r["frame"] for r in whole] == list(range(40))
    for step in (7, 20):
        chunks = plan_chunks([str(folder)], step)
        assert all(c.at_cuts for c in chunks) and len(chunks) == -(-40 // step)
        assert _rows(folder, step) == whole, step


def test_a_parallel_run_not_told_spreads_its_frames_over_the_processes(clip: Path,
                                                                        tmp_path: Path) -> None:
    from fivepoint_sports.batch.plan import (
        CHUNKS_PER_WORKER,
        DEFAULT_CHUNK_FRAMES,
        MIN_CHUNK_FRAMES,
        parallel_chunk_frames,
    )

    # 40 frames on 2 processes: 4 tasks each, 5 frames a task
    assert parallel_chunk_frames([str(clip)], 2) == max(MIN_CHUNK_FRAMES,
                                                        -(-40 // (CHUNKS_PER_WORKER * 2)))
    assert parallel_chunk_frames([str(clip)], 64) == MIN_CHUNK_FRAMES
    stills = [tmp_path / f"s{i}.png" for i in range(3000)]
    for p in stills:
        p.write_bytes(b"")  # counted, not read
    assert parallel_chunk_frames([str(tmp_path)], 2) == 3000 // (CHUNKS_PER_WORKER * 2)
    assert parallel_chunk_frames([str(tmp_path)], 1) == DEFAULT_CHUNK_FRAMES  # at most
    # untracked, chunks are cut where the frames fall (no shot to keep whole)
    chunks = plan_chunks([str(clip)], 7, at_cuts=False)
    assert not any(c.at_cuts for c in chunks)
    assert [(c.start, c.stop) for c in chunks][:2] == [(0, 7), (7, 14)]
    folder = plan_chunks([str(tmp_path)], 1000, at_cuts=False)
    assert [len(c.sources) for c in folder] == [1000, 1000, 1000]
