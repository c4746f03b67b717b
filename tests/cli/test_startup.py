"""Start-up: building any command's parser (``gvfit CMD --help``) imports nothing heavy.

The wall time itself is measured by ``scripts/bench_cli_startup.py`` (not a timed test);
this pins its cause: numpy, scipy, pint, pandas, lmfit, emcee, matplotlib and jsonschema are
imported only when a command runs.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from gvfit.cli import COMMANDS

HEAVY = ("numpy", "scipy", "pint", "pandas", "lmfit", "emcee", "matplotlib", "jsonschema")


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_command_help_imports_nothing_heavy(command):
    code = (
        "import sys, contextlib, io\n"
        "from gvfit.cli import main\n"
        "try:\n"
        f"    with contextlib.redirect_stdout(io.StringIO()): main([{command!r}, '--help'])\n"
        "except SystemExit as exc:\n"
        "    assert exc.code == 0, exc.code\n"
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]", f"gvfit {command} --help imported {proc.stdout.strip()}"


def test_the_fit_command_does_not_import_the_comparison_statistics():
    """``gvfit fit`` swaps its output folder with :mod:`gvfit.batch.folders`; importing the
    batch package must not pull the comparison statistics (scipy.stats, ~0.7 s of start-up)."""
    code = (
        "import sys\nimport gvfit.batch.folders\n"
        "print('scipy.stats' in sys.modules, 'gvfit.fitting.compare' in sys.modules)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "False False"


def test_a_single_file_fit_imports_no_scipy_optimize_or_special(tmp_path):
    """``gvfit fit FILE`` (least squares, sampling, gate, record) runs on gvfit's own ports
    (:mod:`gvfit.fitting.optimizers`, :mod:`gvfit.fitting.special`): importing
    scipy.optimize with scipy.special costs ~0.4 s of every fit. numba itself imports the
    bare ``scipy`` package and ``scipy.linalg.cython_blas``; nothing else of scipy is
    expected."""
    example = Path(__file__).resolve().parents[2] / "examples" / "data" / "sbr_unfilled.csv"
    code = (
        "import sys\n"
        "from gvfit.cli import main\n"
        f"code = main(['fit', {str(example)!r}, '--out', {str(tmp_path / 'out')!r}])\n"
        "print(code, sorted(m for m in sys.modules if m.split('.')[:2] in (['scipy', 'optimize'], "
        "['scipy', 'special'], ['scipy', 'stats'], ['scipy', 'fft'])))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-1] == "0 []", proc.stdout
