"""``fivepoint simulate``: the paper's simulation (Chen 2016, Sec. VII-A)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich import box
from rich.table import Table

from .common import PLOT_SUFFIXES, check_output, console, fail


def simulate(
    trials: Annotated[int, typer.Option(min=1, help="Trials per noise level.", metavar="N")
                      ] = 1000,
    seed: Annotated[int, typer.Option(help="Random seed.", metavar="N")] = 0,
    experiment: Annotated[str, typer.Option(
        help="fig17: noise on every point; fig18: on one at a time.",
        metavar="fig17|fig18")] = "fig17",
    plot: Annotated[Path | None, typer.Option(
        help="Draw the curves here (fig18: an image per point).", dir_okay=False,
        metavar="FILE.png")] = None,
) -> None:
    """Reproduce the simulation of Chen (2016), section VII-A.

    Mean errors of 5P-calib and 3D-calib, with and without bundle adjustment, at each
    noise level, and against the paper's figures at sigma = 3 px.

    \b
    Example:
      fivepoint simulate --trials 200 --experiment fig18 --plot fig18.png
    """
    from ..lab import paper_simulation as sim

    if experiment not in ("fig17", "fig18"):
        raise fail(f"unknown experiment {experiment!r}: use fig17 or fig18")
    check_output(plot, "--plot", PLOT_SUFFIXES)
    studies = [("all points", None)] if experiment == "fig17" else \
        [(f"noise on {n} only", (i,)) for i, n in enumerate("ABCDE")]
    all_rows = []
    for label, noisy in studies:
        with console.status(f"simulating ({label}, {trials} trials per level)..."):
            rows = sim.run_noise_study(trials=trials, seed=seed, noisy_points=noisy)
        all_rows.append((label, rows))
        failed = sum(r.failures for r in rows)
        table = Table(title=f"Chen 2016 Sec. VII-A, {label}: mean absolute errors, {trials} "
                            "trials per level", caption=f"T in cm, angles in deg, f in px; "
                            f"{failed} failed trials", box=box.SIMPLE_HEAD, pad_edge=False)
        for col in ("method", "sigma", "dTx", "dTy", "dTz", "dpan", "dtilt", "droll", "df"):
            table.add_column(col, justify="left" if col == "method" else "right", no_wrap=True)
        for r in rows:
            e = r.errors
            table.add_row(r.method, f"{r.sigma:.1f}",
                          *(f"{e[c]:.2f}" for c in sim.COLUMNS[:3]),
                          *(f"{e[c]:.3f}" for c in sim.COLUMNS[3:6]), f"{e['df_px']:.1f}")
        console.print(table)
        if noisy is None:
            cmp = Table(title="against the paper at sigma = 3 px", box=box.SIMPLE_HEAD,
                        pad_edge=False)
            for col in ("method", "quantity", "ours", "paper", "ours <= paper"):
                cmp.add_column(col, no_wrap=True)
            for method, what, ours, paper, ok in sim.compare_with_paper(rows):
                cmp.add_row(method, what, f"{ours:.3f}", f"{paper:.3f}",
                            "[green]yes[/]" if ok else "[red]no[/]")
            console.print(cmp)
    if plot is not None:
        written = []
        try:
            if len(all_rows) == 1:
                sim.plot_curves(all_rows[0][1], str(plot))
                written.append(plot)
            else:
                for label, rows in all_rows:
                    stem = plot.with_name(f"{plot.stem}_{label.split()[2]}{plot.suffix}")
                    sim.plot_curves(rows, str(stem), title=f"Chen 2016, Fig. 18: {label}")
                    written.append(stem)
        except (RuntimeError, OSError) as exc:
            raise fail(str(exc)) from None
        console.print(f"plot written to {', '.join(str(w) for w in written)}")
