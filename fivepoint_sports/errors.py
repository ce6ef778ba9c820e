"""Exceptions raised by fivepoint-sports."""

from __future__ import annotations


class DegenerateConfigurationError(ValueError):
    """The points cannot determine a camera; the message says which condition failed and why."""


class CourtFileError(ValueError):
    """A court file, court name or parameter is wrong; the message names file, field and problem."""

    def __init__(self, file: str | None, problem: str, field: str | None = None) -> None:
        self.file, self.field, self.problem = file, field, problem
        where = f"field `{field}`: " if field else ""
        super().__init__(f"{file}: {where}{problem}" if file else f"{where}{problem}")
