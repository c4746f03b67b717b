"""The options the commands share, in one module: one spelling (and one check) per option.

``gvfit validate``, ``fit``, ``batch``, ``compare`` and ``report`` spell each option alike,
so a hint such as "pass --sheet NAME" holds whichever command raised it. Choices come from
the library's ``Literal`` types (:mod:`gvfit.fitting.choices`); building a parser imports
nothing heavy (no numpy, pint, jsonschema).

Loader options:

Read options (``--sheet``, ``--decimal-comma``, ``--delimiter``, ``--unit``, ``--column``,
``--accept-range``)
and one flag per metadata key of ``measurement_metadata.schema.json`` that a command line
can give as text (``--sample-height 10mm``, ``--temperature 23degC``, ``--E0 1.5MPa``,
``--stress-strain-curve FILE``, ...). Flags keep the schema's case (``--E0``, ``--E-inf``)
because the lab writes E0 so. The metadata key ``seed`` (the seed that generated synthetic
data) is ``--data-seed``: ``--seed`` is the random seed of a fit.
"""

from __future__ import annotations

import argparse
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

from gvfit.data.names import metadata_keys
from gvfit.data.plausible import ACCEPTABLE
from gvfit.data.problems import DataError
from gvfit.errors import GvfitError
from gvfit.fitting.choices import MODEL_CHOICES, NOISE_CHOICES

if TYPE_CHECKING:  # the parser is built without numpy: measurement imports it
    from gvfit.data.measurement import Measurement, MeasurementSet

_CLI_TYPES = ("string", "boolean", "integer")
# metadata key -> flag where the plain spelling would mean something else on a command line
_RENAMED = {"seed": "--data-seed"}
READ_OPTIONS = ("sheet", "decimal_comma", "delimiter", "unit", "column", "accept_range")


def metadata_flags(skip: Collection[str] = ()) -> dict[str, str]:
    """Metadata key -> flag, for every key a command line can give as text.

    Parameters
    ----------
    skip : collection of str
        Metadata keys to leave out.

    Returns
    -------
    dict of str to str
        Flag of every quantity, string, boolean or integer key of
        ``measurement_metadata.schema.json`` (``seed`` is ``--data-seed``).
    """
    out = {}
    for key, spec in metadata_keys().items():
        if key in skip:
            continue
        if spec.schema.get("$ref") == "#/$defs/quantity" or spec.schema.get("type") in _CLI_TYPES:
            out[key] = _RENAMED.get(key, "--" + key.replace("_", "-"))
    return out


def metadata_dest(key: str) -> str:
    """The argparse ``dest`` of a metadata flag.

    Parameters
    ----------
    key : str
        The metadata key.

    Returns
    -------
    str
        ``"meta_<key>"``.
    """
    return f"meta_{key}"


def add_load_options(parser: argparse.ArgumentParser, *, skip: Collection[str] = ()) -> None:
    """Add the read options and metadata flags to ``parser``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the flags go into a "reading the data file" group and a
        metadata group.
    skip : collection of str
        Read options (names of :data:`READ_OPTIONS`) or metadata keys to leave out, where
        the command gives the flag another meaning (``fit --formulation`` chooses one).
    """
    read = parser.add_argument_group("reading the data file")
    if "sheet" not in skip:
        read.add_argument("--sheet", help="sheet of an .xlsx workbook")
    if "decimal_comma" not in skip:
        read.add_argument(
            "--decimal-comma",
            action="store_true",
            help="numbers use a decimal comma (0,52); fields are then ';'-separated",
        )
    if "delimiter" not in skip:
        read.add_argument("--delimiter", help="field delimiter of a text table (default: detected)")
    if "unit" not in skip:
        read.add_argument(
            "--unit",
            action="append",
            metavar="COLUMN=UNIT",
            help="unit of a column whose header has none, by role or header (repeatable), e.g. --unit V=mm/s",
        )
    if "column" not in skip:
        read.add_argument(
            "--column",
            action="append",
            metavar="HEADER=ROLE",
            help="role of a column with an unrecognised name (repeatable), e.g. --column 'v_crack [mm/s]=V'",
        )
    if "accept_range" not in skip:
        read.add_argument(
            "--accept-range",
            action="append",
            metavar="NAME",
            choices=ACCEPTABLE,
            help="accept values of NAME outside its plausible range for elastomer "
            f"tearing (repeatable; one of {', '.join(ACCEPTABLE)}); the "
            "acceptance is recorded in the result",
        )
    meta = parser.add_argument_group("metadata (measurement_metadata.schema.json; quantities with a unit)")
    keys = metadata_keys()
    for key, flag in metadata_flags(skip).items():
        desc = str(keys[key].schema.get("description", ""))
        meta.add_argument(flag, dest=metadata_dest(key), metavar="VALUE", help=desc.replace("%", "%%"))


def _pairs(values: list[str] | None, what: str) -> dict[str, str]:
    out = {}
    for v in values or []:
        key, sep, val = v.partition("=")
        if not sep or not key.strip() or not val.strip():
            raise DataError.single(
                f"--{what} {v!r}: write {what.upper()}=VALUE, e.g. "
                + ("V=mm/s" if what == "unit" else "'v_crack [mm/s]=V'")
            )
        out[key.strip()] = val.strip()
    return out


def load_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """Keyword arguments of :func:`gvfit.data.load` from the options of :func:`add_load_options`.

    Plain JSON values (picklable for worker processes): the flags' text, with the metadata
    flags of boolean and integer keys in their type (``--synthetic true`` -> True,
    ``--data-seed 7`` -> 7); the loader checks the rest.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (options a command skipped are absent and taken as not given).

    Returns
    -------
    dict of str to object
        ``sheet``, ``decimal``, ``delimiter``, ``units``, ``columns``, ``accept_range`` when
        given, and one entry per metadata flag given.

    Raises
    ------
    DataError
        When a ``--unit`` or ``--column`` value is not ``NAME=VALUE`` (metadata text that
        does not read as its type is passed on as text, for the loader to refuse).
    """
    kw: dict[str, Any] = {
        "sheet": getattr(args, "sheet", None),
        "decimal": "," if getattr(args, "decimal_comma", False) else ".",
        "delimiter": getattr(args, "delimiter", None),
        "units": _pairs(getattr(args, "unit", None), "unit"),
        "columns": _pairs(getattr(args, "column", None), "column"),
    }
    accept = sorted(set(getattr(args, "accept_range", None) or []))
    if accept:  # only when given: the batch's up-to-date keys of other runs stay the same
        kw["accept_range"] = accept
    given = {key: getattr(args, metadata_dest(key), None) for key in metadata_flags()}
    if any(v is not None for v in given.values()):
        from gvfit.data.metadata import text_value

        # a flag's text in the schema's type ("true", "1955"); the loader checks the rest
        kw.update({key: text_value(key, v) for key, v in given.items() if v is not None})
    return kw


def select_formulation(loaded: Measurement | MeasurementSet, formulation: str | None, file: str) -> Measurement:
    """The measurement that ``--formulation`` names (or the only one).

    Parameters
    ----------
    loaded : Measurement or MeasurementSet
        What :func:`gvfit.data.load` returned for the file.
    formulation : str or None
        The formulation named by ``--formulation``.
    file : str
        The data file, named in the message.

    Returns
    -------
    Measurement
        The named formulation, or the only measurement.

    Raises
    ------
    DataError
        If a long-format file holds several formulations and none or an unknown one is
        named, or a formulation is named for a file without a formulation column.
    """
    from gvfit.data.measurement import MeasurementSet

    if isinstance(loaded, MeasurementSet):
        names = list(loaded.names)
        if formulation is None:
            if len(loaded) == 1:
                return loaded[0]
            raise DataError.single(
                f"holds formulations {', '.join(map(repr, names))}: choose one with --formulation NAME", file
            )
        if formulation not in loaded:
            import difflib

            close = difflib.get_close_matches(formulation, names, n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise DataError.single(
                f"--formulation {formulation!r} is not in the file (valid: {', '.join(map(repr, names))}){hint}", file
            )
        return loaded[formulation]
    if formulation is not None:
        raise DataError.single(
            f"--formulation {formulation!r} given, but this file has no "
            "formulation column (it holds one measurement); drop "
            "--formulation",
            file,
        )
    return loaded


class OptionError(GvfitError, ValueError):
    """A command-line option's value is wrong; the message names the option and the rule.

    Parameters
    ----------
    message : str
        The option, its value and the rule it broke.
    value : object, optional
        The offending text (kept as the attribute ``value``).
    """

    def __init__(self, message: str, value: object = None) -> None:
        super().__init__(message)
        self.value = value


def quantity(text: str, si_unit: str, what: str) -> float:
    """The value of a quantity option in ``si_unit``: ``'5 kJ/m^2'`` -> 5000.0.

    Read by the library's one quantity parser (:func:`gvfit.data.quantity.to_si`). A bare
    number is accepted only where ``si_unit`` is ``"1"`` (a ratio).

    Parameters
    ----------
    text : str
        The option's text, a number with a unit (e.g. ``"10 mm"``, ``"5 %"``).
    si_unit : str
        The SI unit to convert to (``"J/m^2"``, ``"Pa"``, ``"m/s"``, ``"kg/m^3"``, ``"1"``).
    what : str
        The option's flag, named in the message.

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    OptionError
        If ``text`` is not a number with a unit, lacks its unit, or has one of the wrong
        dimension; the message names the option ``what``.
    """
    from gvfit.data.quantity import QuantityError, to_si

    try:
        return to_si(text, si_unit, what)
    except QuantityError as exc:
        if exc.rule == "no unit":  # on a command line every value is text: say it plainly
            raise OptionError(f"{what} {text!r} needs a unit (in {si_unit})", value=text) from None
        raise OptionError(str(exc), value=text) from None


# -- fit settings (fit, batch, compare) --------------------------------------------------------
MIN_MAX_STEPS = 100
"""Smallest ``--max-steps`` accepted: below it no chain can pass the convergence gate."""

MODEL_HELP = (
    "zener: the exact Zener model (default); kelvin-voigt: its limit lam = "
    "E_inf/E0 -> inf, no w_c plateau and no jump; auto: fit both, keep the one "
    "the BIC prefers (both are compared in the result either way)"
)
NOISE_HELP = (
    "auto (default): errors-in-variables for the Zener model with G0, V0 and Lam free, else "
    "lognormal; errors-in-variables: V is noisy too, its scatter fitted beside that of G "
    "(and the file's dV used when given): G_c intervals of nominal size when V has scatter; "
    "lognormal: one multiplicative scatter of G at the measured V, with the file's dG when given; "
    "student-t: heavy-tailed residuals, one outlier does not drag the curve. "
    "Windows with one branch only are read lognormal. A joint fit (several files) is lognormal"
)


def seed_arg(text: str) -> int:
    """Argparse type of ``--seed``: an integer >= 0 (numpy's generators refuse others).

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    int
        The seed.

    Raises
    ------
    argparse.ArgumentTypeError
        When ``text`` is not an integer or is negative.
    """
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} must be >= 0 (a random seed)")
    return value


def max_steps_arg(text: str) -> int:
    """Argparse type of ``--max-steps``: an integer >= :data:`MIN_MAX_STEPS`.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    int
        The cap on MCMC steps per walker.

    Raises
    ------
    argparse.ArgumentTypeError
        When ``text`` is not an integer or is below :data:`MIN_MAX_STEPS`.
    """
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < MIN_MAX_STEPS:
        raise argparse.ArgumentTypeError(
            f"{value} must be >= {MIN_MAX_STEPS} (steps per walker; a shorter chain cannot "
            "show convergence; use --no-mcmc for a quick look)"
        )
    return value


def add_fit_settings(p: Any) -> None:
    """Add the settings of every fit: ``--no-mcmc --seed --model --noise --max-steps --quiet``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument("--no-mcmc", action="store_true", help="least squares + Laplace only: quick, never final (exit 3)")
    p.add_argument(
        "--seed", type=seed_arg, default=0, help="random seed, >= 0 (default 0); the data's own seed is --data-seed"
    )
    p.add_argument("--model", choices=MODEL_CHOICES, default="zener", help=MODEL_HELP)
    p.add_argument("--noise", choices=NOISE_CHOICES, default=None, help=NOISE_HELP)
    p.add_argument(
        "--max-steps",
        type=max_steps_arg,
        default=30000,
        help=f"cap on MCMC steps per walker, >= {MIN_MAX_STEPS} (default 30000)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


# -- design guidance (fit --report, report, batch, compare) -------------------------------------
def add_guidance_options(p: Any, *, E0: bool = True) -> None:
    """Add the design-guidance options (``--target-Gc``, ``--service-G``, ...).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    E0 : bool
        Add ``--E0`` too; False where the loader's metadata flag ``--E0``
        (:func:`add_load_options`) is already there and serves both.
    """
    p.add_argument("--target-Gc", help="target transition fracture energy, e.g. '5 kJ/m^2'")
    p.add_argument("--service-G", help="fracture energy in service, e.g. '1 kJ/m^2'")
    p.add_argument("--service-strain", help="applied strain in service (ratio or %%), needs --E0")
    if E0:
        p.add_argument("--E0", help="rubbery modulus for the strain check, e.g. '1 MPa'")
    p.add_argument(
        "--wave-speed", help="shear-wave speed for the inertia check, e.g. '20 m/s' (default sqrt(E0/(3 rho)))"
    )
    p.add_argument("--density", help="mass density for the shear-wave speed, e.g. '1100 kg/m^3' (default 1000 kg/m^3)")


def guidance_kwargs(args: Any) -> dict[str, float | None]:
    """The guidance options in SI (keyword arguments of :func:`gvfit.report.write_report`).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of :func:`add_guidance_options` (``--E0`` may come from the
        metadata flag instead).

    Returns
    -------
    dict of str to float or None
        ``target_G_c`` and ``service_G`` (J/m^2), ``service_strain`` (1), ``E0`` (Pa),
        ``wave_speed`` (m/s), ``density`` (kg/m^3); None where not given.

    Raises
    ------
    OptionError
        If a value lacks its unit or has one of the wrong dimension.
    """

    def si(text: str | None, unit: str, what: str) -> float | None:
        return None if text is None else quantity(text, unit, what)

    e0 = getattr(args, "E0", None) or getattr(args, metadata_dest("E0"), None)
    return {
        "target_G_c": si(args.target_Gc, "J/m^2", "--target-Gc"),
        "service_G": si(args.service_G, "J/m^2", "--service-G"),
        "service_strain": si(args.service_strain, "1", "--service-strain"),
        "E0": si(e0, "Pa", "--E0"),
        "wave_speed": si(getattr(args, "wave_speed", None), "m/s", "--wave-speed"),
        "density": si(getattr(args, "density", None), "kg/m^3", "--density"),
    }


# -- batch options (batch, compare) -----------------------------------------------------------
# a batch fits every formulation of a long-format file: --formulation labels nothing here
BATCH_SKIPS_METADATA = ("formulation",)


def add_batch_options(p: Any) -> None:
    """Fit settings (as ``gvfit fit`` spells them) and the loader's options.

    Adds the fit settings, ``--jobs``, ``--executor``, ``--force`` and the reading and metadata
    options (applied to every file; no ``--formulation``: a batch fits every formulation).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    add_fit_settings(p)
    p.add_argument("--jobs", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument(
        "--executor", metavar="dask://HOST:PORT", help="run on a Dask distributed scheduler instead of local processes"
    )
    p.add_argument("--force", action="store_true", help="refit even datasets that are up to date")
    # applies to every file; --E0 also serves the guidance's strain check
    add_load_options(p, skip=BATCH_SKIPS_METADATA)


def settings_from(args: argparse.Namespace, report: bool = True) -> Any:
    """The batch runner's ``FitSettings`` from :func:`add_batch_options`' options (checked before any fit).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit batch`` or ``gvfit compare``.
    report : bool
        Write each dataset's HTML report.

    Returns
    -------
    FitSettings
        The settings every dataset is fitted with (``min_steps`` is 1500, or ``max_steps``
        when that is smaller).

    Raises
    ------
    OptionError
        When a guidance option is malformed (e.g. a quantity without a valid unit).
    DataError
        When a ``--unit`` or ``--column`` value is not ``NAME=VALUE``.
    """
    from gvfit.batch import FitSettings

    return FitSettings(
        mcmc=not args.no_mcmc,
        seed=args.seed,
        model=args.model,
        noise=args.noise or "auto",
        max_steps=args.max_steps,
        min_steps=min(1500, args.max_steps),
        report=report,
        guidance=guidance_kwargs(args),
        load=load_kwargs(args),
    )


# -- fixed values (fit, joint fit) ------------------------------------------------------------
def fixed_value(name: str, text: str, si_unit: str) -> float:
    """One ``--fix NAME=VALUE`` in ``si_unit``: a bare number is SI, else a quantity.

    Read by the library's quantity parser (:func:`gvfit.data.quantity.to_si`).

    Parameters
    ----------
    name : str
        The parameter fixed (``G0``, ``V0``, ``lam``, ``Lam``, ...).
    text : str
        Its value as given: a bare number (taken in ``si_unit``) or a number with a unit.
    si_unit : str
        The parameter's SI unit (``"J/m^2"`` for G0, ``"m/s"`` for V0, ``"1"`` for lam, Lam).

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    FitError
        Naming the item, the rule and the parameter's SI unit.
    """
    from gvfit.data.quantity import QuantityError, is_bare_number, to_si
    from gvfit.fitting.errors import FitError

    if is_bare_number(text):
        return float(text)
    try:
        return to_si(text, si_unit, f"--fix {name}")
    except QuantityError as exc:
        raise FitError(f"--fix {name}={text!r}: {exc.reason} ({name} is in {si_unit})", value=text) from None
