"""A fit whose record does not determine l (the scaling limit) gives no l to the scaling and
no draws of l or lam, and says why (nothing silently dropped, no prior numbers as results)."""

from __future__ import annotations

from dataclasses import replace

import pytest

import gvfit
from gvfit.fitting.derived import Estimate
from gvfit.fitting.errors import FitError

NOTE = "scaling limit lam, Lam -> inf at fixed G_c, V1, V2: the data do not determine it"


def _limit_record(r):
    """The record of ``r`` as a scaling-limit fit writes it: lam, Lam and l null with a note
    (the chain is still the full model's, whose l and lam draws are the prior's)."""
    null = lambda e, n: Estimate(None, None, None, e.unit, note=f"{n}: {NOTE}")  # noqa: E731
    parameters = {**r.parameters, **{n: null(r.parameters[n], n) for n in ("lam", "Lam")}}
    derived = {**r.derived, "l": null(r.derived["l"], "l")}
    return replace(r, parameters=parameters, derived=derived)


def test_compare_pairs_l_only_from_records_that_determine_it(mcmc_fit):
    limit = _limit_record(mcmc_fit)
    cmp = gvfit.compare({"full": mcmc_fit, "limit_a": limit, "limit_b": limit})
    assert cmp.scaling is None  # one fit determines l: no scaling against l
    left_out = [n for n in cmp.notes if "left out of the scaling against l" in n]
    assert sorted(n.split(":")[0] for n in left_out) == ["limit_a", "limit_b"]
    assert all(NOTE in n for n in left_out)
    frame = cmp.to_frame()
    assert NOTE in frame.loc["limit_a", "notes"] and frame.loc["full", "notes"] == ""
    assert frame.attrs["notes"] == list(cmp.notes)
    assert "note: limit_a: left out" in repr(cmp)


def test_draws_of_quantities_the_record_leaves_undetermined_raise_with_its_note(mcmc_fit):
    limit = _limit_record(mcmc_fit)
    with pytest.raises(FitError, match=r"no draws of \['l'\].*the data do not determine it"):
        limit.draws("l")
    with pytest.raises(FitError, match=r"no draws of \['Lam', 'lam'\]"):
        limit.draws("G_c", "lam", "Lam")
    assert limit.draws("G_c")["G_c"].size == mcmc_fit.draws("G_c")["G_c"].size
    with pytest.warns(UserWarning, match=r"left out \['Lam', 'l', 'lam'\]"):
        every = limit.draws()
    assert "G_c" in every and not {"l", "lam", "Lam"} & set(every)
