"""``gvfit fit FILE``: fit one measurement file, write DIR/result.json + DIR/chain.npz.

Exit status: 0 when the result is final (or least-squares-only with --no-mcmc), 3 when it
did not converge (the record is still written, marked "not-converged"), 2 on bad input.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

from gvfit.fitting.errors import FitError

EXIT_NOT_CONVERGED = 3


def _quantity(text: str, si_unit: str, what: str) -> float:
    from gvfit.data.units import quantity_to_si, split_quantity

    parts = split_quantity(text.strip())
    if parts is None:
        raise FitError(f"{what} {text!r} must be a number with a unit, e.g. '10 mm'")
    value, unit = parts
    if not unit:
        if si_unit == "1":
            return value
        raise FitError(f"{what} {text!r} needs a unit (in {si_unit})")
    try:
        return quantity_to_si(value, unit, si_unit)
    except Exception as exc:
        raise FitError(f"{what} {text!r}: {exc}") from exc


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise FitError(f"{what} {item!r} must be NAME=VALUE, e.g. lam=1000")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "fit", help="fit the velocity-jump model to one G-V file",
        description="Fit G(V) = G0 w_ratio(V/V0; lam, Lam) (Zener) or its Kelvin-Voigt limit: "
        "least squares from data-driven starts, then emcee to a convergence gate. Writes "
        "DIR/result.json (schema data_schemas/fit_result.schema.json) and DIR/chain.npz.")
    p.add_argument("file", help="data file (.csv .tsv .txt .xlsx .json), see gvfit data docs")
    p.add_argument("--sample-height", help="sample height L with unit, e.g. 10mm")
    p.add_argument("--out", help="output directory (default: fit-<file stem>)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--no-mcmc", action="store_true", help="least squares + Laplace only")
    p.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter (G0 J/m^2, V0 m/s, lam, Lam), repeatable")
    p.add_argument("--prior", action="append", default=[], metavar="NAME=MEDIAN,SIGMA_LN",
                   help="log-normal prior, e.g. lam=800,0.2 (lam from DMA, 20 %% scatter)")
    p.add_argument("--cutoff-length", help="known cutoff l with unit (fixes Lam = L/l)")
    for name, unit in (("E0", "Pa"), ("E-inf", "Pa"), ("eps-c", "1"), ("mu", "Pa"),
                       ("eta", "Pa*s")):
        p.add_argument(f"--{name}", help=f"known {name} with unit ({unit}) for the physical "
                       "parameters")
    p.add_argument("--model", choices=["zener", "kelvin-voigt", "auto"], default="zener")
    p.add_argument("--noise", choices=["lognormal", "errors-in-variables", "student-t"],
                   default="lognormal")
    p.add_argument("--formulation", help="which formulation of a long-format file to fit")
    p.add_argument("--max-steps", type=int, default=30000, help="cap on MCMC steps")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--report", action="store_true",
                   help="also write DIR/report/ (self-contained HTML, PNG/SVG figures, summary.md/.json)")


def run(args: argparse.Namespace) -> int:
    import gvfit.data
    from gvfit.fitting.api import fit
    from gvfit.fitting.derived import KnownPhysical
    from gvfit.fitting.priors import LogNormal

    meta = {} if args.sample_height is None else {"sample_height": args.sample_height}
    loaded = gvfit.data.load(args.file, **meta)
    if isinstance(loaded, gvfit.data.MeasurementSet):
        if args.formulation is None and len(loaded) != 1:
            raise FitError(f"{args.file} holds formulations {list(loaded.names)}: "
                           "choose one with --formulation")
        m = loaded[args.formulation if args.formulation is not None else 0]
    else:
        m = loaded
    fix = {}
    for k, v in _pairs(args.fix, "--fix").items():
        try:
            fix[k] = float(v)
        except ValueError:
            raise FitError(f"--fix {k}={v!r}: the value must be a number (SI units)") from None
    priors = {}
    for k, v in _pairs(args.prior, "--prior").items():
        try:
            med, sig = (float(x) for x in v.split(","))
        except ValueError:
            raise FitError(f"--prior {k}={v!r} must be MEDIAN,SIGMA_LN e.g. lam=800,0.2") from None
        priors[k] = LogNormal(med, sig)
    known_kw = {}
    for attr, unit in (("E0", "Pa"), ("E_inf", "Pa"), ("eps_c", "1"), ("mu", "Pa"),
                       ("eta", "Pa*s")):
        text = getattr(args, attr)
        if text is not None:
            known_kw[attr] = _quantity(text, unit, f"--{attr.replace('_', '-')}")
    cutoff = None if args.cutoff_length is None else _quantity(args.cutoff_length, "m",
                                                                "--cutoff-length")
    command = "gvfit " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    result = fit(m, model=args.model, noise=args.noise, fix=fix, priors=priors,
                 cutoff_length=cutoff, known=KnownPhysical(**known_kw) if known_kw else None,
                 mcmc=not args.no_mcmc, seed=args.seed, max_steps=args.max_steps,
                 progress=not args.quiet, command=command)
    out = Path(args.out) if args.out else Path(f"fit-{Path(args.file).stem}")
    from gvfit.data.schemas import validate_record

    # the record must satisfy the published schema before anything is written
    validate_record("fit_result", result.to_json(), label=str(out / "result.json"))
    path = result.save(out)
    print(result.summary())
    print(f"wrote {path}" + (f" and {out / 'chain.npz'}" if result.chain is not None else ""))
    if args.report:
        from gvfit.report import write_report

        print(f"wrote {write_report(out, m)}")
    return EXIT_NOT_CONVERGED if result.status == "not-converged" else 0
