"""A run planned as :class:`Chunk` s: one video's frames ``start..stop-1``, or consecutive images
of one folder, each calibrated on its own (its tracker cold-starts at its first frame), so that
a chunked run gives the same rows in one process as in many, whatever order the chunks finish
in.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from itertools import groupby
from pathlib import Path

from ..media import is_video
from .sources import expand_inputs, frame_positions

#: frames per task of a parallel run unless told otherwise: at most this many ...
DEFAULT_CHUNK_FRAMES = 500
#: ... and about this many tasks per process (a run of fewer frames is spread over them: a
#: folder of 40 stills, or a 400-frame clip, on 2 processes), but no fewer frames than
#: :data:`MIN_CHUNK_FRAMES` a task (each starts cold)
CHUNKS_PER_WORKER = 4
MIN_CHUNK_FRAMES = 5


def sequences(paths: list[str]) -> list[list[str]]:
    """Inputs that follow one another as one camera's frames: each video alone, the images of
    one folder together (in name order); tracking runs within a sequence, a cut restarts it."""
    def key(p: str) -> tuple[str, str]:
        return ("video", p) if is_video(p) else ("images", str(Path(p).parent))

    return [list(group) for _, group in groupby(paths, key=key)]


def _video_length(path: str) -> int:
    """Frames of a video as its container says: 0 when it does not say, 1 when the file cannot
    be opened (it will give one row saying why)."""
    import cv2  # here: the command line starts without OpenCV

    cap = cv2.VideoCapture(path)
    try:
        return max(int(cap.get(cv2.CAP_PROP_FRAME_COUNT)), 0) if cap.isOpened() else 1
    finally:
        cap.release()


@dataclass(frozen=True)
class Chunk:
    """One task: frames ``start .. stop - 1`` of one video (``stop`` None: to its end), or the
    images ``sources`` of one folder, in order, their frames ``indices`` (each image's position
    among the run's images of its folder, :func:`.frame_positions`).

    Frames listed in ``skip`` (source, frame) are already done: they are read and tracked
    through (so that the frames after them track as they did) but not returned. ``files`` are
    the absolute paths read (``sources`` are the names as given, written to the CSV);
    ``expected`` is how many frames the chunk should return (0 when unknown). A video's chunk
    ``at_cuts`` runs from its first shot cut at or after ``start`` (``start`` itself when 0)
    to before its first cut at or after ``stop``: it begins where a tracker starts afresh
    anyway, so that the chunks of a run give the rows of the clip calibrated whole. A folder's
    chunk at cuts does the same over its images (``start`` and ``stop`` frame indices; its
    ``sources`` run from the image before its start to the folder's end).
    """

    sources: tuple[str, ...]
    files: tuple[str, ...]
    video: bool
    start: int = 0
    stop: int | None = None
    skip: frozenset[tuple[str, int]] = frozenset()
    expected: int = 0
    indices: tuple[int, ...] = ()
    at_cuts: bool = False

    @property
    def label(self) -> str:
        if self.video:
            end = "end" if self.stop is None else str(self.stop - 1)
            cuts = " (at its cuts)" if self.at_cuts else ""
            return f"{self.sources[0]} frames {self.start}-{end}{cuts}"
        if self.at_cuts:
            end = "end" if self.stop is None else str(self.stop - 1)
            return f"{Path(self.sources[0]).parent} images {self.start}-{end} (at its cuts)"
        if len(self.sources) == 1:
            return self.sources[0]
        return f"{self.sources[0]} .. {self.sources[-1]} ({len(self.sources)} images)"


def _bounds(n: int, step: int | None) -> list[tuple[int, int | None]]:
    """Chunk boundaries of a video of ``n`` frames (0: unknown); the last runs to the end."""
    if not step or n <= step:
        return [(0, None)]
    starts = list(range(0, n, step))
    return [(s, s + step) for s in starts[:-1]] + [(starts[-1], None)]


def _by_source(pairs: Iterable[tuple[str, int]]) -> dict[str, set[int]]:
    out: dict[str, set[int]] = {}
    for source, index in pairs:
        out.setdefault(source, set()).add(int(index))
    return out


def _replay_from(first: int, starts: set[int] | None) -> int:
    """Where a chunk resumes to give its first missing frame ``first`` as the run before did:
    the last of that run's cold starts ``starts`` at or before it (its shot's start, which
    may lie in the chunk before: a run's chunks begin at cuts), else the input's first frame
    (where every run starts cold); ``first`` itself when they are not known."""
    if starts is None:
        return first
    return max((s for s in starts if s <= first), default=0)


def plan_chunks(inputs: list[str], chunk_frames: int | None = None,
                done: Iterable[tuple[str, int]] = frozenset(),
                shot_starts: Iterable[tuple[str, int]] | None = None,
                at_cuts: bool = True) -> list[Chunk]:
    """The chunks of a run, in input order.

    ``chunk_frames`` frames (or images of one folder) per chunk; None or 0: one chunk per video
    and per folder sequence. Frames in ``done`` (source, frame) are not calibrated again: a
    chunk with every frame done is dropped, the others stop after their last missing frame.
    A chunk starts at its first missing frame (a cold start there) or, given the frames where
    the earlier run's tracker started cold (``shot_starts``, :func:`.shot_starts`), at the
    start of the shot that was cut off, the done frames replayed and not returned: a resumed
    run then gives the rows an uninterrupted one gives. Untracked (``at_cuts`` False), the
    chunks are cut where the frames fall: there is no shot to keep whole.
    """
    if chunk_frames is not None and chunk_frames < 0:
        raise ValueError(f"chunk_frames must be >= 0, got {chunk_frames}")
    step = chunk_frames or None
    done_by_source = _by_source(done)
    starts_by_source = None if shot_starts is None else _by_source(shot_starts)
    chunks: list[Chunk] = []
    paths = expand_inputs(inputs)
    position = dict(zip(paths, frame_positions(paths)))
    for group in sequences(paths):
        if is_video(group[0]):
            for path in group:
                starts = None if starts_by_source is None else starts_by_source.get(path, set())
                chunks.extend(_video_chunks(path, step, done_by_source.get(path, set()),
                                            starts, at_cuts))
            continue
        if at_cuts and step and len(group) > step and not any(p in done_by_source
                                                              for p in group):
            chunks.extend(_image_chunks_at_cuts(group, [position[p] for p in group], step))
            continue
        for i in range(0, len(group), step or len(group)):
            piece = group[i:i + (step or len(group))]
            index = [position[p] for p in piece]
            missing = [k for k, p in enumerate(piece)
                       if index[k] not in done_by_source.get(p, ())]
            if not missing:
                continue
            cold = None if starts_by_source is None else {
                k for k, p in enumerate(piece) if index[k] in starts_by_source.get(p, ())}
            first = _replay_from(missing[0], cold)
            piece, index = piece[first:missing[-1] + 1], index[first:missing[-1] + 1]
            skip = frozenset((p, k) for p, k in zip(piece, index)
                             if k in done_by_source.get(p, ()))
            chunks.append(Chunk(tuple(piece), tuple(os.path.abspath(p) for p in piece), False,
                                skip=skip, expected=len(missing), indices=tuple(index)))
    return chunks


def _image_chunks_at_cuts(group: list[str], index: list[int], step: int) -> list[Chunk]:
    """A folder's images in chunks of ``step``, moved to the shot cuts as a video's are
    (:attr:`Chunk.at_cuts`): each holds the image before its nominal start (to tell a cut
    there) and every image after it to the folder's end (it runs on to the first cut at or
    after its nominal stop); ``start`` and ``stop`` are frame indices."""
    out = []
    for i in range(0, len(group), step):
        first = max(i - 1, 0)
        stop = index[i + step] if i + step < len(group) else None
        out.append(Chunk(tuple(group[first:]), tuple(os.path.abspath(p) for p in group[first:]),
                         False, index[i], stop, expected=min(step, len(group) - i),
                         indices=tuple(index[first:]), at_cuts=True))
    return out


def _video_chunks(path: str, step: int | None, done: set[int],
                  starts: set[int] | None, at_cuts: bool = True) -> list[Chunk]:
    """A video's chunks: of ``step`` frames, moved to the shot cuts (:attr:`Chunk.at_cuts`)
    when none of its frames is done (and ``at_cuts``), else from where each resumes (its
    shot's start)."""
    n = _video_length(path)
    if not done:
        bounds = _bounds(n, step)
        return [Chunk((path,), (os.path.abspath(path),), True, start, stop,
                      expected=(n if stop is None else stop) - start if n else 0,
                      at_cuts=at_cuts and len(bounds) > 1) for start, stop in bounds]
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
        first = _replay_from(missing[0], starts)
        # replayed and not returned: the done frames, and those before its first missing one
        # (a replay from before ``start`` goes through the chunk before's frames)
        between = (i for i in done if i >= first) if last_stop is None else \
            (i for i in range(first, last_stop) if i in done)
        skip = frozenset((path, i) for i in (*between, *range(first, missing[0])))
        out.append(Chunk((path,), (os.path.abspath(path),), True, first, last_stop, skip,
                         len(missing) if n else 0))
    return out


def parallel_chunk_frames(inputs: list[str], workers: int) -> int:
    """The frames per task of a parallel run on ``workers`` processes when not told:
    :data:`DEFAULT_CHUNK_FRAMES`, or fewer where the run's frames would not give each process
    :data:`CHUNKS_PER_WORKER` tasks (the frames counted from the containers and folders)."""
    total = total_expected(plan_chunks(inputs))
    if total is None:
        return DEFAULT_CHUNK_FRAMES
    share = -(-total // max(CHUNKS_PER_WORKER * workers, 1))
    return int(min(DEFAULT_CHUNK_FRAMES, max(MIN_CHUNK_FRAMES, share)))


def total_expected(chunks: Iterable[Chunk]) -> int | None:
    """Frames the chunks should give (None when a video does not say its length)."""
    chunks = list(chunks)
    if any(c.video and c.expected == 0 for c in chunks):
        return None
    return sum(c.expected for c in chunks) or None
