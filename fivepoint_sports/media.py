"""What kind of file an input is, by its name: an image (one frame) or a video (its frames)."""

from __future__ import annotations

from pathlib import Path

IMAGE_SUFFIXES = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp"}
VIDEO_SUFFIXES = {".mp4", ".mov", ".avi", ".mkv", ".m4v", ".mpg", ".mpeg", ".webm", ".ts"}


def is_video(path: str | Path) -> bool:
    """Whether a name is a video's (by its suffix)."""
    return Path(path).suffix.lower() in VIDEO_SUFFIXES
