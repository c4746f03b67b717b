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

from gvfit.data.curve import StressStrainCurve
from gvfit.data.load import load, load_set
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
