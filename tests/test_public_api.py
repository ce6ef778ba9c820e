"""The public API: every name of ``__all__`` importable from the top, the CONVENTIONS.md names
among them, the heavy ones loaded only when used."""

from __future__ import annotations

import subprocess
import sys

import fivepoint_sports


def test_every_public_name_is_importable_from_the_top() -> None:
    for name in fivepoint_sports.__all__:
        assert getattr(fivepoint_sports, name) is not None, name
    assert set(fivepoint_sports.__all__) <= set(dir(fivepoint_sports))
    # the names CONVENTIONS.md fixes
    from fivepoint_sports import (  # noqa: F401
        load_court,
        refine,
        solve_five_point,
        solve_five_point_batch,
    )


def test_importing_the_package_loads_no_solver_detector_viewer_or_renderer() -> None:
    code = ("import sys, fivepoint_sports as fp; "
            "print(sorted(m for m in ('cv2', 'rerun', 'scipy', 'fivepoint_sports.synth.renderer', "
            "'fivepoint_sports.frames.cold') if m in sys.modules)); "
            "fp.calibrate_image; print('fivepoint_sports.frames.cold' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split("\n")
    assert out[0] == "[]" and out[1] == "True"


def test_an_unknown_name_is_an_attribute_error() -> None:
    try:
        fivepoint_sports.no_such_name  # noqa: B018
    except AttributeError as exc:
        assert "no_such_name" in str(exc)
    else:
        raise AssertionError("no AttributeError")


def test_the_command_line_starts_without_opencv_scipy_or_rerun() -> None:
    """``fivepoint --help`` and the parsing of any command load none of the heavy libraries:
    each command imports what it runs."""
    code = ("import sys, fivepoint_sports.cli.app; "
            "print(sorted(m for m in ('cv2', 'scipy', 'rerun', 'distributed') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
