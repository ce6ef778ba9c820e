"""The ``fivepoint`` command line (typer): ``app`` and one module per command."""

from .app import app, main

__all__ = ["app", "main"]
