"""The measured points behind a saved fit, for plots and residuals.

``result.json`` holds the fitted points (``data.points``) since schema version 2, so a saved
fit is re-reported without its data file. :func:`resolve_points` finds them, in this order,
and never uses a file whose hash differs from the one the fit recorded:

1. the Measurement passed by the caller (checked against the recorded hash);
2. the points in the record;
3. for records written before the points were recorded: the cache ``report/points.json``,
   then the data file named in the record, reloaded and checked against the recorded hash.

If none works the report is made without points and says why (``DataPoints.note``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gvfit._io import atomic_write_text
from gvfit.data.digest import sha256_file
from gvfit.report.draws import Array

CACHE = "points.json"


@dataclass(frozen=True)
class DataPoints:
    """Measured V (m/s) and G (J/m^2) with how G was obtained; arrays empty when unknown.

    Attributes
    ----------
    V : ndarray
        Crack velocities, m/s.
    G : ndarray
        Fracture energies, J/m^2, one per velocity.
    G_formula : str or None
        How G was obtained from the raw columns, when recorded.
    origin : str
        Where the points came from: ``"measurement"``, ``"record"``, ``"cache"`` or
        ``"file"`` (``"none"`` when not found).
    note : str or None
        Why there are no points (when ``origin`` is ``"none"``).
    """

    V: Array
    G: Array
    G_formula: str | None
    origin: str
    note: str | None = None

    @property
    def available(self) -> bool:
        """Whether any points are known (V and G non-empty)."""
        return self.V.size > 0


def _none(note: str) -> DataPoints:
    return DataPoints(np.empty(0), np.empty(0), None, "none", note)


def _from_measurement(m, origin: str) -> DataPoints:
    prov = getattr(m, "provenance", None)
    return DataPoints(
        np.asarray(m.V, dtype=float), np.asarray(m.G, dtype=float), getattr(prov, "G_formula", None), origin
    )


def pick_formulation(loaded, formulation: str | None):
    """The measurement of one formulation from what :func:`gvfit.data.load` returned.

    Parameters
    ----------
    loaded : Measurement or MeasurementSet
        A loaded file; a single measurement is returned as is.
    formulation : str or None
        The formulation wanted, when the file holds several.

    Returns
    -------
    Measurement or None
        That formulation when present; else the only one of a one-formulation set; else
        None (several formulations and none named or matching).
    """
    import gvfit.data

    if isinstance(loaded, gvfit.data.MeasurementSet):
        if formulation is not None and formulation in loaded:
            return loaded[formulation]
        return loaded[0] if len(loaded) == 1 else None
    return loaded


def resolve_points(result, directory: Path | None = None, measurement=None) -> DataPoints:
    """The points of ``result`` (see the module notes for the search order).

    Parameters
    ----------
    result : FitResult
        The fit record (its recorded data hash, points, file name and formulation).
    directory : pathlib.Path or None
        The fit's output folder: holds the ``report/points.json`` cache (written when a
        measurement is given to a record without points) and resolves a relative data-file
        name. None: no cache, data file relative to the working directory.
    measurement : Measurement, optional
        The data the fit was made on; checked against the recorded SHA-256.

    Returns
    -------
    DataPoints
        The points, or empty points whose ``note`` says why none were found (missing or
        changed data file, in-memory data, formulation not in the file).

    Raises
    ------
    ReportError
        When ``measurement`` is given and its SHA-256 differs from the recorded one.
    """
    sha = result.data.get("sha256")
    cache = None if directory is None else Path(directory) / "report" / CACHE
    if measurement is not None:
        from gvfit.fitting.inputs import as_fit_data
        from gvfit.report.errors import ReportError

        given = as_fit_data(measurement, None).sha256
        if sha and given != sha:
            raise ReportError(
                f"the data given are not the data of this fit: their SHA-256 {given[:12]}... differs "
                f"from the recorded {sha[:12]}... (file {result.data.get('file')!r}); give the fitted "
                "file, or refit"
            )
        pts = _from_measurement(measurement, "measurement")
        if cache is not None and getattr(result.data, "points", None) is None:
            atomic_write_text(
                cache,
                json.dumps(
                    {
                        "sha256": sha,
                        "V": pts.V.tolist(),
                        "G": pts.G.tolist(),
                        "G_formula": pts.G_formula,
                        "unit": {"V": "m/s", "G": "J/m^2"},
                    }
                )
                + "\n",
            )
        return pts
    rec = getattr(result.data, "points", None)
    if rec is not None:
        V, G = rec.arrays()
        return DataPoints(V, G, rec.G_formula, "record")
    if cache is not None and cache.is_file():
        d = json.loads(cache.read_text())
        if d.get("sha256") == sha:
            return DataPoints(np.asarray(d["V"], float), np.asarray(d["G"], float), d.get("G_formula"), "cache")
    name = result.data.get("file")
    if not name or name == "<in-memory>":
        return _none("the fit was made from in-memory data: points not available")
    candidates = [Path(name)]
    if directory is not None and not Path(name).is_absolute():
        candidates.append(Path(directory) / name)
    for path in candidates:
        if path.is_file():
            if sha and sha256_file(path) != sha:
                return _none(f"data file {path} has changed since the fit (SHA-256 differs): points not shown")
            import gvfit.data

            m = pick_formulation(gvfit.data.load(str(path)), result.data.get("formulation"))
            if m is None:
                return _none(f"formulation {result.data.get('formulation')!r} not in {path}")
            return _from_measurement(m, "file")
    return _none(
        f"data file {name} not found: points not shown (pass the measurement, or run "
        "from the directory the fit was made in)"
    )
