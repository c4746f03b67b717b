"""``gvfit fit FILE``: fit one measurement file, write DIR/result.json + DIR/chain.npz.

Every option and the output folder are checked before the data are read or fitted. The
folder's contents come from one run: everything is written into a hidden temporary folder
beside it, which then replaces the folder (an earlier fit is replaced only with
``--overwrite``); an interruption leaves the earlier folder as it was and no temporary one.

Exit status (:data:`gvfit.cli.EXIT_CODES`): 0 when the result is final, 3 when it is not
(not converged, or least squares only with ``--no-mcmc``; the record is still written and
marked), 2 on bad input, 130 when interrupted.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from gvfit.cli.exit_codes import EXIT_NOT_FINAL
from gvfit.cli.options import (
    OptionError,
    add_fit_settings,
    add_guidance_options,
    add_load_options,
    fixed_value,
    guidance_kwargs,
    quantity,
)
from gvfit.cli.output import RESULT_FILE, check_output_folder, stamp_command, write_folder
from gvfit.fitting.errors import FitError

# metadata flags that fit gives another meaning: --formulation chooses one of a
# long-format file (it does not label the file)
FIT_SKIPS_METADATA = ("formulation",)


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        if "=" not in item:
            raise FitError(f"{what} {item!r} must be NAME=VALUE, e.g. lam=1000")
        k, v = (part.strip() for part in item.split("=", 1))
        if k in out:
            raise FitError(
                f"{what} {k} is given twice ({k}={out[k]} and {k}={v}): give each parameter once", value=item
            )
        out[k] = v
    return out


def fixed_values(items: list[str]) -> dict[str, float]:
    """``--fix`` values in the parameters' SI units: ``G0='3 kJ/m^2'`` -> 3000.0.

    A bare number is taken as SI (J/m^2 for G0, m/s for V0, dimensionless lam and Lam).

    Parameters
    ----------
    items : list of str
        The ``NAME=VALUE`` items of every ``--fix``.

    Returns
    -------
    dict of str to float
        Parameter name -> value in its SI unit.

    Raises
    ------
    FitError
        When an item is not ``NAME=VALUE``, names a parameter twice or an unknown
        parameter, or has a value that does not read in the parameter's unit.
    """
    from gvfit.fitting.parameters import UNITS

    fix = {}
    for k, v in _pairs(items, "--fix").items():
        if k not in UNITS:
            raise FitError(f"--fix {k}={v}: unknown parameter {k!r}; valid: {', '.join(UNITS)}")
        fix[k] = fixed_value(k, v, UNITS[k])
    return fix


def add_parser(subparsers: Any) -> None:
    """Register ``gvfit fit``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = subparsers.add_parser(
        "fit",
        help="fit the velocity-jump model to one G-V file",
        description="Fit G(V) = G0 w_ratio(V/V0; lam, Lam) (Zener) or its Kelvin-Voigt limit: "
        "least squares from data-driven starts, then emcee to a convergence gate. Writes "
        "DIR/result.json (schema data_schemas/fit_result.schema.json) and DIR/chain.npz. "
        "The file is read as 'gvfit validate' reads it, with the same options.",
    )
    p.add_argument(
        "file",
        nargs="+",
        help="data file(s) (.csv .tsv .txt .xlsx .json); check them first "
        "with 'gvfit validate FILE'; formats: data_schemas/table.schema.json. Several files "
        "make one joint fit (see the joint options)",
    )
    p.add_argument(
        "--out",
        help="output folder (default: fit-<file stem>); it must be new, "
        "empty, or hold an earlier fit to replace with --overwrite",
    )
    p.add_argument(
        "--overwrite", action="store_true", help="replace the earlier fit in --out (all of it: result, chain, report)"
    )
    add_fit_settings(p)
    p.add_argument(
        "--fix",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="fix a parameter, with a unit or in SI (G0 J/m^2, V0 m/s, lam, Lam "
        "dimensionless), e.g. --fix G0='3 kJ/m^2' --fix lam=1000; repeatable",
    )
    p.add_argument(
        "--prior",
        action="append",
        default=[],
        metavar="NAME=MEDIAN,SIGMA_LN",
        help="log-normal prior, e.g. lam=800,0.2 (lam from DMA, 20 %% scatter)",
    )
    p.add_argument("--cutoff-length", help="known cutoff l with unit (fixes Lam = L/l)")
    for name, unit in (("eps-c", "1"), ("mu", "Pa"), ("eta", "Pa*s")):
        p.add_argument(f"--{name}", help=f"known {name} with unit ({unit}) for the physical parameters")
    p.add_argument("--formulation", help="which formulation of a long-format file to fit")
    p.add_argument(
        "--report",
        action="store_true",
        help="also write DIR/report/ (self-contained HTML, PNG/SVG figures, summary.md/.json)",
    )
    # --E0/--E-inf are metadata flags: recorded with the data and used for the physical
    # parameters
    add_load_options(p, skip=FIT_SKIPS_METADATA)
    # the report's design-guidance options (used with --report); --E0 is the metadata flag above
    add_guidance_options(p, E0=False)
    from gvfit.cli.fit_joint import add_joint_options

    add_joint_options(p)


def prior_values(items: list[str]) -> dict[str, tuple[float, float]]:
    """``--prior`` values: ``lam=800,0.2`` -> ``{"lam": (800.0, 0.2)}`` (median, sigma_ln).

    Parameters
    ----------
    items : list of str
        The ``NAME=MEDIAN,SIGMA_LN`` items of every ``--prior``; the median is in the
        parameter's SI unit, sigma_ln the standard deviation of its logarithm.

    Returns
    -------
    dict of str to tuple of (float, float)
        Parameter name -> (median, sigma_ln) of its log-normal prior.

    Raises
    ------
    FitError
        When an item is malformed, names a parameter twice or an unknown parameter.
    """
    from gvfit.fitting.parameters import UNITS

    priors = {}
    for k, v in _pairs(items, "--prior").items():
        if k not in UNITS:
            raise FitError(f"--prior {k}={v}: unknown parameter {k!r}; valid: {', '.join(UNITS)}")
        try:
            med, sig = (float(x) for x in v.split(","))
        except ValueError:
            raise FitError(f"--prior {k}={v!r} must be MEDIAN,SIGMA_LN e.g. lam=800,0.2") from None
        priors[k] = (med, sig)
    return priors


def run(args: argparse.Namespace) -> int:
    """Check every option and the output folder, read, fit, write the folder in one swap.

    Several data files (or the joint options) make a joint fit (:mod:`gvfit.cli.fit_joint`).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit fit``.

    Returns
    -------
    int
        0 when the result is final, 3 when it is not (the record is still written).

    Raises
    ------
    GvfitError
        Before anything is read or fitted: a bad option value, guidance options without
        ``--report``, or an output folder that cannot take the run (:class:`OptionError`);
        then a data file that cannot be read (:class:`DataError`). Printed by
        :func:`gvfit.cli.main` with exit status 2.
    """
    import gvfit.data
    from gvfit.cli.fit_joint import joint_fix_priors, wants_joint

    if wants_joint(args):
        from gvfit.cli.fit_joint import run as run_joint

        if args.noise not in (None, "lognormal"):
            raise OptionError(
                f"--noise {args.noise} is for one file: a joint fit (several files or the joint "
                "options) has the log-normal noise model, one scatter of ln G per group"
            )

        joint_out = Path(args.out) if args.out else Path(f"fit-{Path(args.file[0]).stem}-joint")
        check_output_folder(joint_out, overwrite=args.overwrite)
        return run_joint(args, *joint_fix_priors(args.fix, args.prior))
    args.file = args.file[0]

    given = [
        f
        for f, v in (
            ("--target-Gc", args.target_Gc),
            ("--service-G", args.service_G),
            ("--service-strain", args.service_strain),
            ("--wave-speed", args.wave_speed),
            ("--density", args.density),
        )
        if v is not None
    ]
    if given and not args.report:
        raise FitError(
            f"{', '.join(given)} set the report's guidance: add --report "
            "(or run gvfit report DIR with them after the fit)"
        )
    # every option and the output folder before any reading or fitting
    guidance = guidance_kwargs(args) if args.report else {}
    out = Path(args.out) if args.out else Path(f"fit-{Path(args.file).stem}")
    check_output_folder(out, overwrite=args.overwrite)
    fix = fixed_values(args.fix)
    prior_args = prior_values(args.prior)
    known_text = {}
    for attr, unit in (("eps_c", "1"), ("mu", "Pa"), ("eta", "Pa*s")):
        text = getattr(args, attr)
        if text is not None:
            known_text[attr] = quantity(text, unit, f"--{attr.replace('_', '-')}")
    cutoff = None if args.cutoff_length is None else quantity(args.cutoff_length, "m", "--cutoff-length")
    from gvfit.cli.options import load_kwargs, select_formulation
    from gvfit.fitting.api import fit
    from gvfit.fitting.derived import KnownPhysical
    from gvfit.fitting.priors import LogNormal, Prior

    kwargs = load_kwargs(args)
    m = select_formulation(gvfit.data.load(args.file, **kwargs), args.formulation, args.file)
    priors: dict[str, Prior] = {k: LogNormal(med, sig) for k, (med, sig) in prior_args.items()}
    known_kw: dict[str, float] = {}
    for attr in ("E0", "E_inf"):  # checked and converted to Pa by the loader
        entry = m.metadata.get(attr)
        if attr in kwargs and entry is not None and isinstance(entry.value, (int, float)):
            known_kw[attr] = float(entry.value)
    known_kw.update(known_text)
    result = stamp_command(
        fit(
            m,
            model=args.model,
            noise=args.noise or "auto",
            fix=fix,
            priors=priors,
            cutoff_length=cutoff,
            known=KnownPhysical(**known_kw) if known_kw else None,
            mcmc=not args.no_mcmc,
            seed=args.seed,
            max_steps=args.max_steps,
        ),
        args,
    )
    # the record must satisfy the published schema before anything is written: result.save
    # checks it before it writes, and write_folder swaps the folder in only when all went well

    def write(folder: Path) -> None:
        result.save(folder)
        if args.report:
            from gvfit.report import write_report

            write_report(folder, m, **guidance)

    write_folder(out, write)
    from gvfit.cli.messages import say
    from gvfit.data.plausible import ACCEPTABLE, accepting
    from gvfit.errors import keyword

    # a reason may name the keyword that accepts a range (accept_range={'G_c'}), the outlier
    # line the robust noise model (noise='student-t'): say them as flags
    print(say(result.summary(), [accepting(n) for n in ACCEPTABLE] + [keyword("noise", "student-t")]))
    chain = out / "chain.npz"
    print(f"wrote {out / RESULT_FILE}" + (f" and {chain}" if chain.exists() else ""))
    if args.report:
        print(f"wrote {out / 'report' / 'report.html'}")
    return 0 if result.status == "final" else EXIT_NOT_FINAL
