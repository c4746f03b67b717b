"""``gvfit fit FILE [FILE ...] --share NAMES --shift wlf --Tref "23 degC" --dma dma.csv``.

The joint-fit side of ``gvfit fit``: several files (or one long-format file with several
formulations), a DMA sweep, or replicate pooling make one posterior
(:func:`gvfit.fitting.joint.fit_joint`); the record goes to DIR/result.json (+ chain.npz).
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from gvfit.fitting.choices import SHIFT_KINDS
from gvfit.fitting.errors import FitError


def add_joint_options(p: argparse.ArgumentParser) -> None:
    """Add the joint-fit options of ``gvfit fit`` (used with several files, a DMA sweep, ...).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser of ``gvfit fit``; the options go into their own group.
    """
    g = p.add_argument_group("joint fits (several files, a DMA sweep, replicates)")
    g.add_argument(
        "--share",
        metavar="NAMES",
        help="comma-separated parameters common to all groups (G0,V0,lam,Lam); default for one "
        "material at several temperatures: all four with V0 shifted",
    )
    g.add_argument(
        "--shift",
        choices=SHIFT_KINDS,
        help="time-temperature shift of V0: V0(T) = V0(Tref)/a_T (default wlf for a temperature series)",
    )
    g.add_argument("--Tref", metavar="QUANTITY", help="reference temperature, e.g. '23 degC' (default: first file's)")
    g.add_argument("--dma", metavar="FILE", help="DMA sweep (f, E' and E'' or |E*| and tan delta, T) sharing lam")
    g.add_argument("--dma-temperature", metavar="QUANTITY", help="temperature of a DMA file without a T column")
    g.add_argument(
        "--pool",
        action="store_true",
        help="pool replicate specimens of a formulation partially (fitted between-specimen scatter)",
    )
    g.add_argument(
        "--mu-over-E0", type=float, metavar="RATIO", help="known mu/E0: ties V0 to the DMA's t_fast (needs --dma)"
    )


def wants_joint(args: argparse.Namespace) -> bool:
    """Whether the options ask for a joint fit rather than a fit of one file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit fit``.

    Returns
    -------
    bool
        True for several files, or any of ``--dma``, ``--share``, ``--pool``, ``--shift``,
        ``--Tref``.
    """
    return (
        len(args.file) > 1
        or args.dma is not None
        or args.share is not None
        or args.pool
        or args.shift is not None
        or args.Tref is not None
    )


def write_joint_figures(result: Any, measurements: list[Any], out: Path) -> Path:
    """The joint fit's figures: master curve at Tref and a_T(T) (when shifted), as PNG.

    Parameters
    ----------
    result : JointResult
        The joint fit.
    measurements : list of Measurement
        The fitted measurements, drawn on the master curve.
    out : pathlib.Path
        Folder the figures go into (created).

    Returns
    -------
    pathlib.Path
        ``out``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gvfit.fitting.joint_plots import plot_master_curve, plot_shift_factors

    out.mkdir(parents=True, exist_ok=True)
    ax = plot_master_curve(result, measurements)
    ax.figure.savefig(out / "master_curve.png", dpi=120, bbox_inches="tight")
    plt.close(ax.figure)
    if "shift" in result.record:
        ax = plot_shift_factors(result)
        ax.figure.savefig(out / "shift_factors.png", dpi=120, bbox_inches="tight")
        plt.close(ax.figure)
    return out


def run(args: argparse.Namespace, fix: dict[str, float], priors: dict[str, Any]) -> int:
    """Fit the files jointly; write the folder in one swap; 0 final, 3 not final.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit fit`` (the output folder was checked before).
    fix : dict of str to float
        Fixed parameters in SI, by joint name (:func:`joint_fix_priors`).
    priors : dict of str to Prior
        Priors by joint name (:func:`joint_fix_priors`).

    Returns
    -------
    int
        0 when the joint result is final, 3 when it is not (the record is still written).

    Raises
    ------
    GvfitError
        When a file, the DMA sweep or a temperature cannot be read, or the joint fit's
        options are inconsistent (printed by :func:`gvfit.cli.main`, exit 2).
    """
    import gvfit.data
    from gvfit.cli.options import load_kwargs
    from gvfit.cli.output import command_line
    from gvfit.data.dma import load_dma
    from gvfit.data.schemas import validate_record
    from gvfit.fitting.joint import fit_joint
    from gvfit.fitting.joint_groups import parse_temperature

    kwargs = load_kwargs(args)
    ms: list[Any] = []
    for f in args.file:
        got = gvfit.data.load(f, **kwargs)
        ms.extend(got.measurements if hasattr(got, "measurements") else [got])
    share = None if args.share is None else tuple(s.strip() for s in args.share.split(",") if s.strip())
    Tref = None if args.Tref is None else parse_temperature(args.Tref, "--Tref")
    dma = None if args.dma is None else load_dma(args.dma, temperature=args.dma_temperature)
    result = fit_joint(
        ms,
        share=share,
        shift=args.shift,
        Tref=Tref,
        pool=args.pool,
        dma=dma,
        mu_over_E0=args.mu_over_E0,
        fix=fix,
        priors=priors,
        mcmc=not args.no_mcmc,
        seed=args.seed,
        max_steps=args.max_steps,
        progress=not args.quiet,
    )
    result.record["command"] = command_line(args)  # the command line's provenance, not the library's
    out = Path(args.out) if args.out else Path(f"fit-{Path(args.file[0]).stem}-joint")
    validate_record("fit_result", result.to_json(), label=str(out / "result.json"))
    from gvfit.cli.exit_codes import EXIT_NOT_FINAL
    from gvfit.cli.output import write_folder

    report = bool(getattr(args, "report", False))

    def write(folder: Path) -> None:  # the record, chain and figures: one swap
        result.save(folder)
        if report:
            write_joint_figures(result, ms, folder / "report")

    write_folder(out, write)
    print(result.summary())
    chain = out / "chain.npz"
    print(f"wrote {out / 'result.json'}" + (f" and {chain}" if chain.exists() else ""))
    if report:
        print(f"wrote {out / 'report'}")
    return 0 if result.status == "final" else EXIT_NOT_FINAL


def joint_fix_priors(fix_items: list[str], prior_items: list[str]) -> tuple[dict[str, float], dict[str, Any]]:
    """``--fix NAME=VALUE`` and ``--prior NAME=MEDIAN,SIGMA_LN`` for joint parameter names.

    Names as the joint fit lists them (``lam``, ``C1``, ``C2``, ``Ea``, ``G0[23C]`` ...); a
    value may carry a unit (``C2='101.6 K'``, ``Ea='80 kJ/mol'``), a bare number is SI.
    Linear coordinates (``log10_aT[...]``) take ``MEAN,SD`` as a normal prior.

    Parameters
    ----------
    fix_items : list of str
        The items of every ``--fix`` (an item may hold several, comma-separated).
    prior_items : list of str
        The items of every ``--prior``.

    Returns
    -------
    fix : dict of str to float
        Fixed values in the parameters' SI units.
    priors : dict of str to Prior
        Log-normal (or, for linear coordinates, normal) priors.

    Raises
    ------
    FitError
        When an item is malformed, names a parameter twice or an unknown parameter, or has a
        value that does not read in the parameter's unit.
    """
    from gvfit.cli.options import fixed_value
    from gvfit.fitting.joint_parameters import _TABLE, Normal
    from gvfit.fitting.priors import LogNormal

    seen: dict[tuple[str, str], str] = {}

    def split(item: str, what: str) -> tuple[str, str]:
        if "=" not in item:
            raise FitError(f"{what} {item!r} must be NAME=VALUE, e.g. C1=8.86")
        k, v = (part.strip() for part in item.split("=", 1))
        if (what, k) in seen:
            raise FitError(
                f"{what} {k} is given twice ({k}={seen[what, k]} and {k}={v}): give each parameter once", value=item
            )
        seen[what, k] = v
        return k, v

    fix: dict[str, float] = {}
    # "--fix C1=8.86,C2=101.6" as well as repeated --fix flags
    items = [part for item in fix_items for part in re.split(r",(?=\s*[A-Za-z][\w\[\]\-]*\s*=)", item)]
    for item in items:
        k, v = split(item, "--fix")
        quantity = k.split("[", 1)[0]
        if quantity not in _TABLE:
            raise FitError(
                f"--fix {item}: unknown parameter {k!r}; valid: {', '.join(sorted(_TABLE))} "
                "(with [group] for a group's own)"
            )
        fix[k] = fixed_value(k, v, _TABLE[quantity][0])
    priors: dict[str, Any] = {}
    for item in prior_items:
        k, v = split(item, "--prior")
        try:
            a, b = (float(x) for x in v.split(","))
        except ValueError:
            raise FitError(f"--prior {item!r} must be NAME=MEDIAN,SIGMA_LN e.g. C1=8.86,0.1") from None
        linear = _TABLE.get(k.split("[", 1)[0], ("", "log10"))[1] == "linear"
        priors[k] = Normal(a, b) if linear else LogNormal(a, b)
    return fix, priors
