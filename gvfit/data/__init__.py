"""Fixed-grip measurement data: schemas, loaders, units and validation.

``load(path, **metadata)`` reads a G-V table (.csv, .tsv, .txt, .xlsx, .json) with its
metadata into a :class:`Measurement` (SI arrays ``V`` in m/s and ``G`` in J/m^2, metadata,
provenance), or a :class:`MeasurementSet` for a long-format file with a formulation column.
Bad input raises :class:`DataError` listing every problem with file, line, column and rule.
The rules live in ``data_schemas/`` (see :mod:`gvfit.data.schemas`); besides them, values
outside the plausible magnitudes of elastomer tearing (:mod:`gvfit.data.plausible`), redundant
columns that disagree (:mod:`gvfit.data.redundant`) and G that cannot rise with V
(:mod:`gvfit.data.trend`) are errors.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# name -> defining module. Lazy (PEP 562): importing one light module of this package (for
# example the option parser's gvfit.data.names) does not import the loaders (pandas, pint).
# No submodule may share an exported name: importing gvfit.data.load would have replaced the
# function load as the package's attribute (hence the module is gvfit.data.loader).
_EXPORTS: dict[str, str] = {
    "StressStrainCurve": "gvfit.data.curve",
    "load": "gvfit.data.loader",
    "load_set": "gvfit.data.loader",
    "Measurement": "gvfit.data.measurement",
    "MeasurementSet": "gvfit.data.measurement",
    "Provenance": "gvfit.data.measurement",
    "MetadataEntry": "gvfit.data.metadata",
    "DataError": "gvfit.data.problems",
    "Problem": "gvfit.data.problems",
    "load_schema": "gvfit.data.schemas",
    "validate_record": "gvfit.data.schemas",
    "Summary": "gvfit.data.summary",
    "summarize": "gvfit.data.summary",
    "validate": "gvfit.data.summary",
}

if TYPE_CHECKING:
    from gvfit.data.curve import StressStrainCurve
    from gvfit.data.loader import load, load_set
    from gvfit.data.measurement import Measurement, MeasurementSet, Provenance
    from gvfit.data.metadata import MetadataEntry
    from gvfit.data.problems import DataError, Problem
    from gvfit.data.schemas import load_schema, validate_record
    from gvfit.data.summary import Summary, summarize, validate

__all__ = [
    "DataError",
    "Measurement",
    "MeasurementSet",
    "MetadataEntry",
    "Problem",
    "Provenance",
    "StressStrainCurve",
    "Summary",
    "load",
    "load_schema",
    "load_set",
    "summarize",
    "validate",
    "validate_record",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'gvfit.data' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
