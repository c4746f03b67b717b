"""Command-line options shared by ``gvfit report``, ``compare`` and ``batch``."""

from __future__ import annotations

from typing import Any

from gvfit.report.errors import ReportError


def quantity(text: str | None, si_unit: str, what: str) -> float | None:
    """'5 kJ/m^2' -> 5000.0 (in ``si_unit``); a bare number needs no unit only if si_unit is '1'."""
    if text is None:
        return None
    from gvfit.data.units import quantity_to_si, split_quantity

    parts = split_quantity(text.strip())
    if parts is None:
        raise ReportError(f"{what} {text!r} must be a number with a unit, e.g. '5 kJ/m^2'", value=text)
    value, unit = parts
    if not unit:
        if si_unit == "1":
            return float(value)
        raise ReportError(f"{what} {text!r} needs a unit (in {si_unit})", value=text)
    try:
        return float(quantity_to_si(value, unit, si_unit))
    except Exception as exc:
        raise ReportError(f"{what} {text!r}: {exc}", value=text) from exc


def add_guidance_options(p: Any, *, E0: bool = True) -> None:
    """Add the design-guidance options (``--target-Gc``, ``--service-G``, ...).

    ``E0=False`` where the loader's metadata flag ``--E0``
    (:func:`gvfit.data.cli_options.add_load_options`) is already there and serves both.
    """
    p.add_argument("--target-Gc", help="target transition fracture energy, e.g. '5 kJ/m^2'")
    p.add_argument("--service-G", help="fracture energy in service, e.g. '1 kJ/m^2'")
    p.add_argument("--service-strain", help="applied strain in service (ratio or %%), needs --E0")
    if E0:
        p.add_argument("--E0", help="rubbery modulus for the strain check, e.g. '1 MPa'")
    p.add_argument("--wave-speed", help="shear-wave speed for the inertia check, e.g. '20 m/s' "
                                        "(default sqrt(E0/(3 rho)))")
    p.add_argument("--density", help="mass density for the shear-wave speed, e.g. '1100 kg/m^3' "
                                     "(default 1000 kg/m^3)")


def guidance_kwargs(args: Any) -> dict[str, float | None]:
    """The guidance options in SI (keyword arguments of :func:`gvfit.report.write_report`).

    Raises
    ------
    ReportError
        If a value lacks its unit or has one of the wrong dimension.
    """
    from gvfit.data.cli_options import metadata_dest

    e0 = getattr(args, "E0", None) or getattr(args, metadata_dest("E0"), None)
    return {"target_G_c": quantity(args.target_Gc, "J/m^2", "--target-Gc"),
            "service_G": quantity(args.service_G, "J/m^2", "--service-G"),
            "service_strain": quantity(args.service_strain, "1", "--service-strain"),
            "E0": quantity(e0, "Pa", "--E0"),
            "wave_speed": quantity(getattr(args, "wave_speed", None), "m/s", "--wave-speed"),
            "density": quantity(getattr(args, "density", None), "kg/m^3", "--density")}
