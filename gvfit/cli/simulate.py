"""gvfit simulate: run the discrete minimal lattice and compare its crack speed with the exact relation.

The exact w-V relation (Theorem 1) is the continuum (a -> 0), overdamped (no inertia) limit of
the lattice of Zener elements it was derived from. This command runs that lattice at one
applied w/w0 and prints the steady crack velocity nu = V/V0 it settles to, with its
uncertainty from the steady window, next to the exact nu and their ratio. Spacing in units
of x0 = l sqrt((1 - l/L) mu/(2 E0)) (x0 ~ 0.4 l for mu ~ E0/3); mass = (V0/c_s)^2 with c_s the
shear-wave speed of the lattice. Exit status 3 (not final) when no steady state was reached.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from gvfit.errors import GvfitError
from gvfit.simulate.choices import METHODS


def add_parser(sub: Any) -> None:
    """Attach the ``simulate`` sub-command to ``sub`` (an argparse sub-parsers object).

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "simulate",
        help="simulate the discrete lattice and compare with the exact relation",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--lam", type=float, required=True, help="E_inf/E0 > 1; 'inf' for Kelvin-Voigt")
    p.add_argument("--Lam", type=float, required=True, help="L/l > 1")
    p.add_argument("--w-ratio", type=float, required=True, help="applied w/w0 = G/G0, between 1 and Lam")
    p.add_argument("--spacing", type=float, default=0.1, help="lattice spacing a/x0 (default 0.1)")
    p.add_argument("--mass", type=float, default=0.0, help="inertia (V0/c_s)^2 >= 0 (default 0: overdamped)")
    p.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="steady state by the accelerated period map or by plain time integration "
        "(default auto: accelerated without inertia)",
    )
    p.add_argument("--max-breaks", type=int, default=50_000, help="budget of bond breaks (default 50000)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")


def run(args: argparse.Namespace) -> int:
    """Simulate, print (text or JSON); 0 when steady, 3 when not (the exit-code rule).

    A clean arrest (the lattice crack stops) counts as steady.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit simulate``: lam, Lam, w/w0, spacing a/x0, mass
        (V0/c_s)^2, method, break budget, JSON output.

    Returns
    -------
    int
        0 when a steady state (or an arrest) was reached, 3 (not final) otherwise.

    Raises
    ------
    GvfitError
        When ``--max-breaks`` is below 1, or lam, Lam, w/w0 are out of the model's domain.
    """
    from gvfit.model import nu_of_w
    from gvfit.simulate import simulate

    if args.max_breaks < 1:
        raise GvfitError(f"--max-breaks must be >= 1, got {args.max_breaks}")
    res = simulate(
        args.lam, args.Lam, args.w_ratio, args.spacing, args.mass, method=args.method, max_breaks=args.max_breaks
    )
    nu_exact = float(nu_of_w(args.w_ratio, args.lam, args.Lam))
    ratio = res.nu / nu_exact if math.isfinite(nu_exact) and nu_exact > 0 else math.nan
    if args.json:
        obj = {
            "lam": res.lam if math.isfinite(res.lam) else "inf",
            "Lam": res.Lam,
            "w_ratio": res.w_ratio,
            "spacing": res.spacing,
            "mass": res.mass,
            "status": res.status,
            "nu_simulated": res.nu,
            "nu_simulated_err": res.nu_err,
            "nu_exact": nu_exact if math.isfinite(nu_exact) else None,
            "ratio": ratio if math.isfinite(ratio) else None,
            "breaks": res.breaks,
            "nodes": res.nodes,
            "seconds": res.seconds,
        }
        print(json.dumps(obj, allow_nan=False))
    else:
        print(
            f"lattice lam = {res.lam:g}, Lam = {res.Lam:g}, w/w0 = {res.w_ratio:g}, a/x0 = {res.spacing:g}, "
            f"mass = {res.mass:g}"
        )
        print(
            f"  simulated nu = {res.nu:.8g} +- {res.nu_err:.2g}  ({res.status}; {res.breaks} breaks, "
            f"{res.nodes} nodes, {res.seconds:.3g} s)"
        )
        exact = (
            f"{nu_exact:.8g}" if math.isfinite(nu_exact) else "inf (w >= w_inf: no steady overdamped continuum crack)"
        )
        print(f"  exact nu     = {exact}")
        print(f"  ratio        = {ratio:.6g}" if math.isfinite(ratio) else "  ratio        = n/a")
    from gvfit.cli.exit_codes import EXIT_NOT_FINAL

    return 0 if res.steady else EXIT_NOT_FINAL
