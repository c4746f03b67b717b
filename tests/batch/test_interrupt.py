"""Interrupts stop a batch within seconds, cancel queued work, write the summary of what
finished and leave no partial or temporary folder; later runs remove stale ones."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from gvfit.batch import BatchInterrupted, FitSettings, run_batch, task
from gvfit.batch import runner as runner_module
from gvfit.batch.folders import temporary_folder
from gvfit.cli import main

from .fake import fake_fit_into, write_data

FAST = FitSettings(mcmc=False, report=False)
ROOT = Path(__file__).resolve().parents[2]


def _hidden(out: Path) -> list[str]:
    return sorted(p.name for p in out.rglob(".*"))


def _calls(folder: Path) -> list[str]:
    f = folder / "fake_calls.txt"
    return f.read_text().splitlines() if f.exists() else []


@pytest.fixture()
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_serial_interrupt_stops_at_once_and_writes_summary(here, monkeypatch):
    files = write_data(here, "a.csv", "b.csv", "c.csv")
    seen = []

    def fit_into(t, settings, folder):
        seen.append(t.file)
        if t.file.endswith("b.csv"):
            (folder / "partial.txt").write_text("x")
            raise KeyboardInterrupt
        return fake_fit_into(t, settings, folder)

    monkeypatch.setattr(task, "fit_into", fit_into)
    with pytest.raises(BatchInterrupted) as info:
        run_batch(files, here / "out", FAST, progress=False)
    s = info.value.summary
    assert [o.outcome for o in s.outcomes] == ["fitted", "interrupted", "interrupted"]
    assert seen == [str(files[0]), str(files[1])]  # c.csv was never started
    rows = json.loads((here / "out" / "batch_summary.json").read_text())
    assert [r["outcome"] for r in rows] == ["fitted", "interrupted", "interrupted"]
    assert "not run" in rows[2]["note"] and "stopped" in rows[1]["note"]
    assert (here / "out" / "a_csv" / "result.json").is_file()
    assert not (here / "out" / "b_csv").exists() and not (here / "out" / "c_csv").exists()
    assert _hidden(here / "out") == []


def test_cli_interrupt_prints_one_line_and_exits_130(here, monkeypatch, capsys):
    files = write_data(here, "a.csv", "b.csv")

    def fit_into(t, settings, folder):
        raise KeyboardInterrupt

    monkeypatch.setattr(task, "fit_into", fit_into)
    rc = main(["batch", *map(str, files), "--out", "out", "--no-mcmc", "--no-report", "--quiet"])
    cap = capsys.readouterr()
    assert rc == 130
    lines = [ln for ln in cap.err.splitlines() if ln.strip()]
    assert lines == [
        "gvfit batch: interrupted: 0 fitted, 0 up to date, 0 failed, 2 not finished -> out/batch_summary.csv"
    ]
    assert "Traceback" not in cap.err and cap.out == ""


def test_pool_interrupt_cancels_queue_and_ends_running_fits(here, monkeypatch):
    """The interrupt arrives (patched, deterministically) after the first fit finished while
    the other worker is inside a 60 s fit: the batch ends in seconds, not minutes."""
    files = write_data(here, "a.csv", "slow1.csv", "slow2.csv", "slow3.csv", "slow4.csv")
    monkeypatch.setattr(task, "fit_into", fake_fit_into)  # inherited by forked workers
    real = runner_module.as_completed

    def interrupted_after_first(fs):
        it = real(fs)
        yield next(it)
        deadline = time.monotonic() + 30
        while not any(p.name.startswith(".tmp-slow") for p in (here / "out").iterdir()):
            assert time.monotonic() < deadline
            time.sleep(0.05)
        raise KeyboardInterrupt

    monkeypatch.setattr(runner_module, "as_completed", interrupted_after_first)
    t0 = time.monotonic()
    with pytest.raises(BatchInterrupted) as info:
        run_batch(files, here / "out", FAST, jobs=2, progress=False)
    assert time.monotonic() - t0 < 20  # the running fit sleeps 60 s
    outcomes = {Path(o.file).name: o.outcome for o in info.value.summary.outcomes}
    assert outcomes == {
        "a.csv": "fitted",
        "slow1.csv": "interrupted",
        "slow2.csv": "interrupted",
        "slow3.csv": "interrupted",
        "slow4.csv": "interrupted",
    }
    assert _hidden(here / "out") == []  # the killed worker's temporary folder is gone
    assert sorted(p.name for p in (here / "out").iterdir()) == ["a_csv", "batch_summary.csv", "batch_summary.json"]


_SCRIPT = textwrap.dedent("""
    import sys
    from gvfit.batch import task
    from tests.batch.fake import fake_fit_into
    task.fit_into = fake_fit_into  # top level: also in workers however they start
    if __name__ == "__main__":
        from gvfit.cli import main
        sys.exit(main(["batch", "a.csv", "slow.csv", "slow2.csv", "--out", "out", "--no-mcmc",
                       "--no-report", "--quiet", "--jobs", sys.argv[1]]))
""")


@pytest.mark.parametrize("jobs", ["2"])  # jobs=1: test_serial_interrupt_... in process
def test_real_ctrl_c_to_the_process_group(here, jobs):
    """SIGINT to the whole process group, as a terminal's Ctrl-C sends it, once a fit runs."""
    write_data(here, "a.csv", "slow.csv", "slow2.csv")
    (here / "run.py").write_text(_SCRIPT)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.Popen(
        [sys.executable, "run.py", jobs],
        cwd=here,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    deadline = time.monotonic() + 60
    while not (here / "out" / "a_csv").is_dir() or not any(
        p.name.startswith(".tmp-slow") for p in (here / "out").iterdir()
    ):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no fit started"
        time.sleep(0.05)
    t0 = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 15
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert [ln for ln in err.splitlines() if "interrupted" in ln] == [
        "gvfit batch: interrupted: 1 fitted, 0 up to date, 0 failed, 2 not finished -> out/batch_summary.csv"
    ]
    rows = json.loads((here / "out" / "batch_summary.json").read_text())
    assert [r["outcome"] for r in rows] == ["fitted", "interrupted", "interrupted"]
    assert _hidden(here / "out") == []
    assert not (here / "out" / "slow_csv").exists()


def test_later_run_removes_stale_temporary_folders_and_restores_unfinished_swap(here, monkeypatch):
    files = write_data(here, "a.csv", "b.csv")
    out = here / "out"
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = temporary_folder(out / "a_csv")
    stale = stale.with_name(stale.name.replace(f"-{os.getpid()}-", f"-{dead.pid}-"))
    stale.mkdir(parents=True)
    (stale / "result.json").write_text("{")  # truncated: a process killed mid-write
    alive = temporary_folder(out / "b_csv")  # this process is alive: not stale
    alive.mkdir()
    old = out / ".old-b_csv-0123abcd"  # a swap cut between its two renames
    old.mkdir()
    (old / "result.json").write_text("{}")
    monkeypatch.setattr(task, "fit_into", fake_fit_into)
    run_batch(files[:1], out, FAST, progress=False)
    assert not stale.exists() and alive.exists()
    assert (out / "b_csv" / "result.json").read_text() == "{}" and not old.exists()
