"""What every command shares: the consoles, user-facing errors, output checks, the help's
layout and the court names it lists."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import typer
from rich.console import Console
from rich.markup import escape
from typer.core import TyperCommand

from ..courts.loader import list_courts

#: the bundled courts, for the help of every option or argument that takes a court
COURT_NAMES = ", ".join(list_courts())
#: the metavar of a court: a bundled name or a court YAML file
COURT_METAVAR = "NAME|YAML"

# no emoji codes: a file named clip:fire:.jpg is printed as it is
console = Console(emoji=False)

err_console = Console(stderr=True, emoji=False)


def fail(message: str) -> typer.Exit:
    """Print a user-facing error and return the exit to raise."""
    err_console.print(f"[bold red]error:[/] {escape(message)}", highlight=False)
    return typer.Exit(1)


#: what matplotlib writes without extra packages
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def check_output(path: Path | None, option: str, suffixes: tuple[str, ...] = ()) -> None:
    """Fail before any work when ``path``, a file to write, is in no folder or (with
    ``suffixes``) of a kind that cannot be written, rather than after it."""
    if path is None:
        return
    parent = path.parent
    if not parent.is_dir():
        raise fail(f"{option}: {str(parent)!r} is not a folder" if parent.exists() else
                    f"{option}: the folder {str(parent)!r} does not exist; create it first")
    if suffixes and path.suffix.lower() not in suffixes:
        raise fail(f"{option}: {str(path)!r} must end in one of {', '.join(suffixes)}")


def check_not_an_input(outputs: list[tuple[str, Path | None]], inputs: list[str]) -> None:
    """Fail where an output file is one of the inputs (writing it would destroy it), or two
    outputs are the same file."""
    seen: dict[Path, str] = {}
    for option, path in outputs:
        if path is None:
            continue
        target = path.resolve()
        if any(Path(item).resolve() == target for item in inputs):
            raise fail(f"{option}: {str(path)!r} is one of the inputs; writing it would "
                        "destroy it")
        if target in seen:
            raise fail(f"{option} and {seen[target]} are the same file {str(path)!r}")
        seen[target] = option


def pixel_pair(text: str, option: str) -> np.ndarray:
    """``"cx,cy"`` as two finite floats, or a ValueError naming the option."""
    try:
        values = np.array([float(v) for v in text.split(",")])
    except ValueError:
        values = np.array([])
    if values.shape != (2,) or not np.isfinite(values).all():
        raise ValueError(f"{option} must be two numbers in pixels, like 640,360; got {text!r}")
    return values


#: the widest option (or argument) column of a help: a wider one gets a line of its own
HELP_COLUMN = 24


class HelpCommand(TyperCommand):
    """A command whose help fits 80 columns: the option column only as wide as its options
    (up to :data:`HELP_COLUMN`; a wider one, ``--fixed-position / --no-fixed-position``, takes
    a line of its own), and an argument shown by its metavar alone (typer adds its type,
    ``<path>``, which the metavar already says)."""

    def format_options(self, ctx: Any, formatter: Any) -> None:
        sections: dict[str, list[tuple[str, str]]] = {"argument": [], "option": []}
        for param in self.get_params(ctx):
            row = param.get_help_record(ctx)
            if row is None or param.param_type_name not in sections:
                continue
            if param.param_type_name == "argument" and param.metavar:
                row = (param.metavar + ("..." if param.nargs != 1 else ""), row[1])
            sections[param.param_type_name].append(row)
        for title, rows in (("Arguments", sections["argument"]), ("Options", sections["option"])):
            if rows:
                column = max((len(name) for name, _ in rows if len(name) <= HELP_COLUMN),
                             default=HELP_COLUMN)
                with formatter.section(title):
                    formatter.write_dl(rows, col_max=column)
