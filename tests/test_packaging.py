"""The wheel works as the editable install does: built from the sdist of a copy of the checkout
and installed in a fresh venv outside it, the tool knows every court and runs the README's main
job.

The venv sees this environment's packages (numpy, OpenCV, rerun, ...: ``--no-deps``), not this
checkout: the wheel's own ``fivepoint_sports`` comes first on its path, which the test checks.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: what the copy leaves out: the checkout's own build products and caches
NOT_SOURCES = (".git", "build", "dist", "*.egg-info", "__pycache__", ".hypothesis",
               ".pytest_cache", ".ruff_cache", "*.rrd", "out")


def _build(*args: str) -> None:
    """``python -m build`` (or pip) with its isolated build environment from the package
    index; a skip where the index cannot be reached."""
    done = subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True)
    if done.returncode:
        if any(word in done.stderr for word in ("NewConnectionError", "No matching distribution",
                                                 "Could not find a version")):
            pytest.skip("the package index is not reachable: no isolated build")
        raise AssertionError(done.stdout + done.stderr)


@pytest.fixture(scope="module")
def wheel_venv(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path]:
    """(the wheel, the venv's bin folder, a working folder outside the checkout). The wheel
    is built from the sdist, as a release is."""
    pytest.importorskip("build")  # the dev extra's
    tmp = tmp_path_factory.mktemp("packaging")
    src = tmp / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(*NOT_SOURCES))
    dist = tmp / "dist"
    _build("build", "--sdist", "--outdir", str(dist), str(src))
    (sdist,) = dist.glob("fivepoint_sports-*.tar.gz")
    _build("pip", "wheel", "--no-deps", "--quiet", "--wheel-dir", str(dist), str(sdist))
    (wheel,) = dist.glob("fivepoint_sports-*.whl")
    venv.create(tmp / "venv", system_site_packages=True, with_pip=True)
    bin_dir = tmp / "venv" / ("Scripts" if sys.platform == "win32" else "bin")
    subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "--no-deps", "--quiet",
                    str(wheel)], check=True, capture_output=True)
    work = tmp / "work"
    work.mkdir()
    return wheel, bin_dir, work


def run(bin_dir: Path, work: Path, *args: str) -> str:
    done = subprocess.run([str(bin_dir / args[0]), *args[1:]], cwd=work, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_the_wheel_carries_every_module_and_court(wheel_venv: tuple[Path, Path, Path]) -> None:
    wheel, _, _ = wheel_venv
    names = set(zipfile.ZipFile(wheel).namelist())
    modules = {p.relative_to(REPO).as_posix() for p in (REPO / "fivepoint_sports").rglob("*.py")}
    assert modules and modules <= names
    courts = {f"fivepoint_sports/courts/bundled/{p.name}" for p in (REPO / "courts").glob("*.yaml")}
    assert len(courts) >= 6 and courts <= names
    assert "fivepoint_sports/py.typed" in names


def test_the_installed_tool_runs_from_the_wheel(wheel_venv: tuple[Path, Path, Path]) -> None:
    _, bin_dir, work = wheel_venv
    where = run(bin_dir, work, "python", "-c", "import fivepoint_sports; "
                "print(fivepoint_sports.__file__)")
    assert Path(where.strip()).is_relative_to(bin_dir.parent)  # not this checkout
    version = re.search(r'^version = "(.+)"', (REPO / "pyproject.toml").read_text(),
                        re.M).group(1)
    assert run(bin_dir, work, "fivepoint", "--version").strip() == f"fivepoint {version}"
    shipped = sorted(p.stem for p in (REPO / "courts").glob("*.yaml"))
    listed = run(bin_dir, work, "python", "-c", "import fivepoint_sports as fp; "
                 "print(' '.join(fp.list_courts()), fp.load_court('soccer').length)")
    assert listed.split() == [*shipped, "105.0"]
    courts_table = run(bin_dir, work, "fivepoint", "courts")
    assert all(name in courts_table for name in shipped)


def test_the_readme_main_job_runs_from_the_wheel(wheel_venv: tuple[Path, Path, Path]) -> None:
    _, bin_dir, work = wheel_venv
    # the first line of the README's first code block: install && main job
    block = re.search(r"```bash\n(.*?)\n", (REPO / "README.md").read_text()).group(1)
    job = block.split("&&", 1)[1].split()
    assert job[:2] == ["fivepoint", "calibrate"]
    shutil.copytree(REPO / "samples", work / "samples")
    run(bin_dir, work, *job)
    csv_path = work / job[job.index("--csv") + 1]
    rows = csv_path.read_text().splitlines()
    assert len(rows) > 50 and all(",ok," in row for row in rows[1:])
    assert (work / job[job.index("--rrd") + 1]).stat().st_size > 0
