"""Batch: failures reported not fatal, re-runs skip, atomic writes, executors (local, Dask)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from gvfit import _io as atomic
from gvfit.batch import FitSettings, run_batch
from gvfit.cli import main

FAST = FitSettings(mcmc=False, report=False)


@pytest.fixture()
def files(example_copy, tmp_path):
    good = [example_copy("sbr_unfilled.csv"), example_copy("sbr_unfilled_table.json")]
    bad = tmp_path / "data" / "broken.csv"
    bad.write_text("V [m/s],G [J/m^2]\n0.1,abc\n")
    return good, bad


def test_failure_reported_rerun_skips_change_refits(files, tmp_path):
    good, bad = files
    out = tmp_path / "out"
    s = run_batch([*good, bad], out, FAST, progress=False)
    assert s.count("fitted") == 2 and len(s.failed) == 1
    assert s.failed[0].file == str(bad) and "abc" in s.failed[0].error
    rows = json.loads((out / "batch_summary.json").read_text())
    assert {r["outcome"] for r in rows} == {"fitted", "failed"}
    csv = (out / "batch_summary.csv").read_text()
    assert '"failed"' in csv and str(bad) in csv
    s2 = run_batch([*good, bad], out, FAST, progress=False)
    assert s2.count("skipped") == 2 and s2.count("fitted") == 0
    good[0].write_text(good[0].read_text().replace("# thickness: 1 mm", "# thickness: 2 mm"))
    s3 = run_batch(good, out, FAST, progress=False)
    assert s3.count("fitted") == 1 and s3.count("skipped") == 1
    s4 = run_batch(good, out, FitSettings(mcmc=False, report=False, seed=5), progress=False)
    assert s4.count("fitted") == 2  # other settings, other key
    assert not [p for p in out.rglob(".*") if p.name.startswith((".tmp-", ".old-"))]


def test_process_pool_and_long_format(example_copy, tmp_path):
    s = run_batch([example_copy("sbr_crosslink_series.csv")], tmp_path / "o", FAST, jobs=2, progress=False)
    assert s.count("fitted") == 3
    assert sorted(Path(o.out).relative_to(tmp_path / "o").as_posix() for o in s.outcomes) == [
        "data/sbr_crosslink_series_csv__SBR-M12",
        "data/sbr_crosslink_series_csv__SBR-M3",
        "data/sbr_crosslink_series_csv__SBR-M6",
    ]


def test_interrupted_write_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    target = tmp_path / "result.json"
    atomic.atomic_write_text(target, "old\n")

    def boom(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        atomic.atomic_write_text(target, "new" * 10000)
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["result.json"]
    monkeypatch.undo()
    assert oct(os.stat(target).st_mode & 0o777) != "0o600"


def test_failed_swap_leaves_no_result(files, tmp_path, monkeypatch):
    from gvfit.batch import task

    good, _ = files

    def boom(tmp, out):
        raise OSError("disk full")

    monkeypatch.setattr(task, "swap_in", boom)
    s = run_batch(good[:1], tmp_path / "o", FAST, progress=False)
    assert len(s.failed) == 1 and "disk full" in s.failed[0].error
    assert sorted(p.relative_to(tmp_path / "o").as_posix() for p in (tmp_path / "o").rglob("*")) == [
        "batch_summary.csv",
        "batch_summary.json",
        "data",
    ]


def test_cli_exit_code_and_progress(files, tmp_path, capsys):
    good, bad = files
    rc = main(["batch", str(good[0]), str(bad), "--out", str(tmp_path / "o"), "--no-mcmc", "--no-report"])
    cap = capsys.readouterr()
    assert rc == 4 and "FAILED" in cap.out and "1 fitted" in cap.out
    assert "gvfit batch" in cap.err  # the tqdm bar


def test_bad_executor_names_the_rule(tmp_path):
    assert main(["batch", "x.csv", "--out", str(tmp_path), "--executor", "spark://h:1"]) == 2


def test_dask_local_cluster_on_loopback(files, tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask[distributed] not installed (test extra)")
    good, bad = files
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        s = run_batch([*good, bad], tmp_path / "o", FAST, executor="dask://" + address.split("://")[1], progress=False)
    assert s.count("fitted") == 2 and len(s.failed) == 1
