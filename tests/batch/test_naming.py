"""Output folder names: unique and stable (from the relative path); a collision is an error
before any fit."""

from __future__ import annotations

from pathlib import Path, PurePath

import pytest

from gvfit.batch import BatchError, FitSettings, run_batch, task
from gvfit.batch.naming import relative_name

from .fake import fake_fit_into, write_data

FAST = FitSettings(mcmc=False, report=False)


@pytest.fixture()
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(task, "fit_into", fake_fit_into)
    return tmp_path


def test_same_stem_in_two_folders_or_two_formats_get_their_own_folders(here):
    files = write_data(here, "A/data.csv", "B/data.csv", "x.csv")
    (here / "x.tsv").write_text((here / "x.csv").read_text().replace(",", "\t"))
    s = run_batch([*files, here / "x.tsv"], "out", FAST, progress=False)
    assert s.count("fitted") == 4
    assert sorted(Path(o.out).relative_to("out").as_posix() for o in s.outcomes) == [
        "A/data_csv",
        "B/data_csv",
        "x_csv",
        "x_tsv",
    ]
    assert all((Path(o.out) / "result.json").is_file() for o in s.outcomes)


def test_names_do_not_depend_on_the_other_files(here):
    a, b = write_data(here, "A/data.csv", "B/data.csv")
    assert run_batch([a], "out", FAST, progress=False).count("fitted") == 1
    s = run_batch([a, b], "out", FAST, progress=False)
    assert [o.outcome for o in s.outcomes] == ["skipped", "fitted"]  # a kept its folder


def test_relative_name_of_a_file_outside_the_current_folder(here):
    assert relative_name("/elsewhere/lab/run 1.csv") == PurePath("elsewhere/lab/run_1_csv")
    assert relative_name("sub/.hidden.csv") == PurePath("sub/hidden_csv")


@pytest.mark.parametrize(
    ("names", "words"),
    [
        (["a b.csv", "a_b.csv"], "rename one of the files"),
        (["run.csv", "RUN.csv"], "rename one of the files"),  # one folder where case is ignored
    ],
)
def test_colliding_names_are_an_error_before_any_fit(here, names, words):
    files = write_data(here, *names)
    with pytest.raises(BatchError, match=words) as info:
        run_batch(files, "out", FAST, progress=False)
    assert all(n in str(info.value) for n in names)
    assert not (here / "out").exists() and not (here / "fake_calls.txt").exists()


def test_a_file_named_twice_is_an_error(here):
    (f,) = write_data(here, "a.csv")
    with pytest.raises(BatchError, match="a file named twice"):
        run_batch([f, "a.csv"], "out", FAST, progress=False)


def test_a_folder_inside_another_datasets_folder_is_an_error(here):
    files = write_data(here, "a.csv", "a_csv/b.csv")
    with pytest.raises(BatchError, match="inside the folder of"):
        run_batch(files, "out", FAST, progress=False)
