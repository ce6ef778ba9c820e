"""Frames from the inputs a user names: image files, folders of images, globs and videos."""

from __future__ import annotations

import glob
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

IMAGE_SUFFIXES = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp"}
VIDEO_SUFFIXES = {".mp4", ".mov", ".avi", ".mkv", ".m4v", ".mpg", ".mpeg", ".webm", ".ts"}


@dataclass
class Frame:
    """One frame, or the reason there is none (``error``: ``missing``, ``unreadable``, ...)."""

    source: str
    index: int
    time_s: float | None
    image: np.ndarray | None
    error: str = ""


def _folder_media(folder: Path) -> list[str]:
    """The images and videos in ``folder`` (sorted; not in its sub-folders), or [] where it
    holds none or cannot be listed."""
    try:
        return [str(f) for f in sorted(folder.iterdir())
                if f.suffix.lower() in IMAGE_SUFFIXES | VIDEO_SUFFIXES and f.is_file()]
    except OSError:
        return []


def expand_inputs(inputs: list[str]) -> list[str]:
    """Folders become their images and videos (sorted), globs their matches (a matched folder
    its images and videos); other names stay as they are, and so does a folder without images
    or videos, or a glob that matches nothing: each is reported when read (a user's input
    never vanishes from the output). A file named twice (``*.jpg a*.jpg``) is read once, where
    it first comes."""
    out: list[str] = []
    seen: set[Path] = set()
    for item in inputs:
        p = Path(item)
        names = [item]
        if not p.exists() and any(ch in item for ch in "*?["):
            names = sorted(glob.glob(item)) or names
        for name in names:
            for path in (Path(name).is_dir() and _folder_media(Path(name))) or [name]:
                key = Path(path).resolve()
                if key not in seen:
                    seen.add(key)
                    out.append(path)
    return out


def read_frames(path: str, start: int = 0) -> Iterator[Frame]:
    """The frames of an image or video file, from frame ``start``; a file that is missing or
    unreadable yields one Frame with ``error`` set (a truncated video ends early); so does a
    folder (:func:`expand_inputs` leaves only one without images or videos: ``no_images``, or
    ``unreadable`` where it cannot be listed)."""
    p = Path(path)
    if not p.exists():
        yield Frame(path, 0, None, None, "missing")
        return
    if p.is_dir():
        try:
            next(p.iterdir(), None)
        except OSError:
            yield Frame(path, 0, None, None, "unreadable")
            return
        yield Frame(path, 0, None, None, "no_images")
        return
    if p.suffix.lower() not in VIDEO_SUFFIXES:
        image = cv2.imread(str(p), cv2.IMREAD_COLOR)
        if image is None:
            yield Frame(path, 0, None, None, "unreadable")
        elif start == 0:
            yield Frame(path, 0, None, image)
        return
    cap = cv2.VideoCapture(str(p))
    if not cap.isOpened():
        yield Frame(path, 0, None, None, "unreadable")
        return
    fps = cap.get(cv2.CAP_PROP_FPS) or 0.0
    index = 0
    if start > 0:
        cap.set(cv2.CAP_PROP_POS_FRAMES, start)
        index = int(cap.get(cv2.CAP_PROP_POS_FRAMES))
        while index < start:  # seeking is not exact for every codec: read up to it
            if not cap.grab():
                break
            index += 1
    produced = False
    try:
        while True:
            ok, image = cap.read()
            if not ok or image is None:
                break
            produced = True
            yield Frame(path, index, index / fps if fps > 0 else None, image)
            index += 1
    finally:
        cap.release()
    if not produced and start == 0:
        yield Frame(path, 0, None, None, "unreadable")
