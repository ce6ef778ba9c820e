"""Frames from the inputs a user names: image files, folders of images, globs and videos."""

from __future__ import annotations

import glob
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..media import IMAGE_SUFFIXES, VIDEO_SUFFIXES, is_video

#: the largest frame (pixels) a run decodes, by default: 8K is 33 million; a 40000 x 30000 PNG
#: of 3.5 MB made OpenCV raise, and a 20000 x 20000 one took 2.4 GB (``--max-pixels``)
MAX_PIXELS = 100_000_000
#: a video whose frames stop more than this many (and this share) short of the count its
#: container gives is ``truncated`` (containers estimate the count, some by a frame or two)
TRUNCATED_SLACK = 2
TRUNCATED_SHARE = 0.01


@dataclass
class Frame:
    """One frame, or the reason there is none (``error``: ``missing``, ``unreadable``, ...)."""

    source: str
    index: int
    time_s: float | None
    image: np.ndarray | None
    error: str = ""


def natural_key(name: str) -> list[int | str]:
    """Sort key of names in natural order: ``frame2`` before ``frame10``."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(name))]


def _folder_media(folder: Path) -> list[str]:
    """The images and videos in ``folder`` (natural order; not in its sub-folders), or [] where
    it holds none or cannot be listed."""
    try:
        return [str(f) for f in sorted(folder.iterdir(), key=lambda f: natural_key(f.name))
                if f.suffix.lower() in IMAGE_SUFFIXES | VIDEO_SUFFIXES and f.is_file()]
    except OSError:
        return []


def frame_positions(paths: list[str]) -> list[int]:
    """The ``frame`` of each expanded input (:func:`expand_inputs`): an image's position among
    the run's images of its folder, in the order given (a folder's and a glob's in natural
    order); 0 for a video (its frames are its own)."""
    seen: dict[str, int] = {}
    out = []
    for path in paths:
        if is_video(path):
            out.append(0)
            continue
        folder = str(Path(path).resolve().parent)
        out.append(seen.get(folder, 0))
        seen[folder] = out[-1] + 1
    return out


def expand_inputs(inputs: list[str]) -> list[str]:
    """Folders become their images and videos (natural order), globs their matches (a matched folder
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
            names = sorted(glob.glob(item), key=natural_key) or names
        for name in names:
            for path in (Path(name).is_dir() and _folder_media(Path(name))) or [name]:
                key = Path(path).resolve()
                if key not in seen:
                    seen.add(key)
                    out.append(path)
    return out


def read_frames(path: str, start: int = 0, max_pixels: int = MAX_PIXELS) -> Iterator[Frame]:
    """The frames of an image or video file, from frame ``start``; a file that is missing or
    unreadable yields one Frame with ``error`` set (a video cut short ends with one, ``truncated``,
    at the frame where it stopped), one whose
    frames are larger than ``max_pixels`` (told from its header, before decoding) ``too_large``;
    so does a folder (:func:`expand_inputs` leaves only one without images or videos:
    ``no_images``, or ``unreadable`` where it cannot be listed)."""
    import cv2  # here: the command line starts without OpenCV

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
        size = image_size(p)
        if size is not None and size[0] * size[1] > max_pixels:
            yield Frame(path, 0, None, None, "too_large")
            return
        try:
            image = cv2.imread(str(p), cv2.IMREAD_COLOR)
        except cv2.error:  # past OpenCV's own bound, in a format read without a header here
            yield Frame(path, 0, None, None, "too_large")
            return
        if image is None:
            yield Frame(path, 0, None, None, "unreadable")
        elif start == 0:
            yield Frame(path, 0, None, image)
        return
    cap = cv2.VideoCapture(str(p))
    if not cap.isOpened():
        yield Frame(path, 0, None, None, "unreadable")
        return
    if cap.get(cv2.CAP_PROP_FRAME_WIDTH) * cap.get(cv2.CAP_PROP_FRAME_HEIGHT) > max_pixels:
        cap.release()
        yield Frame(path, 0, None, None, "too_large")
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
    expected = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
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
    elif produced and expected - index > max(TRUNCATED_SLACK, TRUNCATED_SHARE * expected):
        yield Frame(path, index, None, None, "truncated")  # where the frames stopped


def image_size(path: str | Path) -> tuple[int, int] | None:
    """(width, height) of a PNG, JPEG, GIF, BMP or WebP file from its header, without decoding
    it; None for another format or a header not understood."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(64 * 1024)
    except OSError:
        return None
    if head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR":
        return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    if head[:6] in (b"GIF87a", b"GIF89a"):
        return int.from_bytes(head[6:8], "little"), int.from_bytes(head[8:10], "little")
    if head[:2] == b"BM" and len(head) >= 26:
        return (int.from_bytes(head[18:22], "little", signed=True),
                abs(int.from_bytes(head[22:26], "little", signed=True)))
    if head[:4] == b"RIFF" and head[8:12] == b"WEBP":
        return _webp_size(head)
    if head[:2] == b"\xff\xd8":
        return _jpeg_size(head)
    return None


def _jpeg_size(head: bytes) -> tuple[int, int] | None:
    """A JPEG's size from its first start-of-frame marker (within the bytes read)."""
    i = 2
    while i + 9 < len(head):
        if head[i] != 0xFF:
            return None
        marker = head[i + 1]
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:  # no length
            i += 2
            continue
        length = int.from_bytes(head[i + 2:i + 4], "big")
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            return int.from_bytes(head[i + 7:i + 9], "big"), int.from_bytes(head[i + 5:i + 7],
                                                                              "big")
        i += 2 + length
    return None


def _webp_size(head: bytes) -> tuple[int, int] | None:
    """A WebP's size from its first chunk (lossy, lossless or extended)."""
    chunk = head[12:16]
    if chunk == b"VP8 " and len(head) >= 30:
        return (int.from_bytes(head[26:28], "little") & 0x3FFF,
                int.from_bytes(head[28:30], "little") & 0x3FFF)
    if chunk == b"VP8L" and len(head) >= 25:
        bits = int.from_bytes(head[21:25], "little")
        return (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1
    if chunk == b"VP8X" and len(head) >= 30:
        return (int.from_bytes(head[24:27], "little") + 1,
                int.from_bytes(head[27:30], "little") + 1)
    return None
