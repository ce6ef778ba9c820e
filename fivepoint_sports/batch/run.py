"""Calibrating a batch: every frame of a chunk in order, tracked within each clip or folder of
frames.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np

from ..courts.model import Court
from ..frames.cold import calibrate_image
from ..frames.result import FrameRecord, FrameResult
from ..frames.tracking import Tracker
from ..outputs.debug_sheet import debug_picture
from ..register.model import ModelLines, model_lines
from .plan import Chunk, plan_chunks
from .sources import Frame, read_frames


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


def run_chunk(chunk: Chunk, court: Court | str, principal_point: np.ndarray | None = None,
              track: bool = True, fix_position: bool = True,
              debug_dir: str | None = None) -> list[FrameRecord]:
    """Calibrate one chunk (in a worker process): its frames' records, in order.

    ``court`` is a Court (it pickles) or a court name / YAML path. With ``debug_dir`` every
    frame is calibrated cold and its debug picture written there by the worker.
    """
    if isinstance(court, str):
        from ..courts.loader import load_court

        court = load_court(court)
    records = []
    for frame, result in iter_chunk(chunk, court, principal_point=principal_point,
                                    track=track and debug_dir is None,
                                    fix_position=fix_position, keep_debug=debug_dir is not None):
        if debug_dir is not None and result is not None:
            debug_picture(debug_dir, frame, result, court)
        records.append(FrameRecord.of(frame, result))
    return records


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
