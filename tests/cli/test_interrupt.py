"""Ctrl-C during ``gvfit fit``: one line, exit 130, and no partial or stale output.

The earlier fit in the output folder survives an interruption at any point before the swap.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gvfit.cli import EXIT_INTERRUPTED, main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "data" / "sbr_unfilled.csv"


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _earlier_fit(folder: Path) -> dict[str, bytes]:
    (folder / "o" / "report").mkdir(parents=True)
    (folder / "o" / "result.json").write_text('{"earlier": true}\n')
    (folder / "o" / "chain.npz").write_bytes(b"earlier chain")
    (folder / "o" / "report" / "report.html").write_text("earlier")
    return _files(folder / "o")


def test_interrupt_during_fit_is_one_line_and_exit_130(tmp_path, monkeypatch, capsys):
    import gvfit.fitting.api

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(gvfit.fitting.api, "fit", interrupted)
    before = _earlier_fit(tmp_path)
    rc = main(["fit", str(EXAMPLE), "--out", str(tmp_path / "o"), "--overwrite", "--quiet"])
    err = capsys.readouterr().err
    assert rc == EXIT_INTERRUPTED == 130
    assert err == "gvfit fit: interrupted\n"
    assert _files(tmp_path / "o") == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]


@pytest.mark.parametrize("stage", ["save", "report"])
def test_interrupt_while_writing_keeps_the_earlier_fit_whole(stage, tmp_path, monkeypatch, capsys):
    """An interrupt after result.json is written (or while the report is drawn) must leave
    neither a half-new folder nor a hidden temporary folder."""
    import gvfit.fitting.result
    import gvfit.report

    real_save = gvfit.fitting.result.FitResult.save

    def save_then_interrupt(self, directory):
        real_save(self, directory)
        assert (Path(directory) / "result.json").exists()
        if stage == "save":
            raise KeyboardInterrupt
        return Path(directory) / "result.json"

    def report_interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(gvfit.fitting.result.FitResult, "save", save_then_interrupt)
    monkeypatch.setattr(gvfit.report, "write_report", report_interrupted, raising=False)
    before = _earlier_fit(tmp_path)
    rc = main(["fit", str(EXAMPLE), "--out", str(tmp_path / "o"), "--overwrite", "--quiet", "--no-mcmc", "--report"])
    assert rc == 130 and capsys.readouterr().err == "gvfit fit: interrupted\n"
    assert _files(tmp_path / "o") == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]  # no .tmp-*/.old-* left


def test_real_sigint_during_fit(tmp_path):
    """A real SIGINT to a running ``gvfit fit`` process (not a simulated exception)."""
    code = "import sys; from gvfit.cli import main; print('ready', flush=True); sys.exit(main(sys.argv[1:]))"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    proc = subprocess.Popen(
        [sys.executable, "-c", code, "fit", str(EXAMPLE), "--out", "o", "--quiet", "--max-steps", "30000"],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline() == "ready\n"
    time.sleep(1.0)  # inside main: importing or fitting (the fit takes several seconds)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, out + err
    assert err == "gvfit fit: interrupted\n"
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary folder


def test_an_interrupt_inside_an_extension_import_is_an_interrupt_not_a_bug(monkeypatch, capsys):
    """Ctrl-C while a pybind11 extension initialises surfaces as ImportError("initialization
    failed") raised from the KeyboardInterrupt: exit 130 and "interrupted", not "internal error"."""
    import gvfit.cli.fit

    def run(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc

    monkeypatch.setattr(gvfit.cli.fit, "run", run)
    assert main(["fit", str(EXAMPLE), "--out", "o"]) == 130
    assert capsys.readouterr().err == "gvfit fit: interrupted\n"


class _InterruptOnCollect:
    """An object whose finaliser receives the SIGINT: Python cannot raise it from there."""

    def __del__(self):
        signal.raise_signal(signal.SIGINT)


def test_a_ctrl_c_python_swallows_still_ends_in_130_and_writes_nothing(tmp_path, monkeypatch, capsys):
    """A SIGINT handled inside a finaliser (as in importlib's module-lock callback) is
    "Exception ignored" by Python and the fit runs on: the command must still end in 130,
    print one line and keep the earlier folder."""
    import gvfit.fitting.api

    real_fit = gvfit.fitting.api.fit
    swallowed = []

    def fit_with_a_swallowed_interrupt(*args, **kwargs):
        _InterruptOnCollect()  # collected at once: the KeyboardInterrupt goes to sys.unraisablehook
        swallowed.append(True)  # ... and the fit carries on
        return real_fit(*args, **kwargs)

    monkeypatch.setattr(gvfit.fitting.api, "fit", fit_with_a_swallowed_interrupt)
    before = _earlier_fit(tmp_path)
    rc = main(["fit", str(EXAMPLE), "--out", str(tmp_path / "o"), "--overwrite", "--quiet", "--no-mcmc"])
    captured = capsys.readouterr()
    assert swallowed == [True]
    assert rc == 130
    assert captured.err == "gvfit fit: interrupted\n"  # no "Exception ignored" traceback
    assert _files(tmp_path / "o") == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored


def test_without_an_interrupt_the_watch_changes_nothing(tmp_path):
    from gvfit.cli import interrupt

    hook = sys.unraisablehook
    with interrupt.watch():
        assert signal.getsignal(signal.SIGINT) is not signal.default_int_handler
        interrupt.check()  # nothing recorded: does not raise
    assert sys.unraisablehook is hook
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt), interrupt.watch():
        signal.raise_signal(signal.SIGINT)
    interrupt.check()  # the flag does not outlive the watch
