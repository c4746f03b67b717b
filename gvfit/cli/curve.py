"""gvfit curve: tabulate (and optionally plot) the exact w-V curve for given lam, Lam.

Reproduces main-text Fig. 4a for the defaults lam = 1e3, Lam = 1e9: velocity V/V0 against
w/w0 with the three energy levels (w0, w_c = lam w0, w_inf) and four velocity scales.
"""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.errors import GvfitError


def add_parser(sub: Any) -> None:
    """Register ``gvfit curve``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "curve",
        help="tabulate/plot the exact model curve w/w0 vs V/V0 (paper Fig. 4a)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--lam", type=float, default=1e3, help="E_inf/E0 > 1; 'inf' for Kelvin-Voigt (default 1e3)")
    p.add_argument("--Lam", type=float, default=1e9, help="L/l >= 1 (default 1e9)")
    p.add_argument("--points", type=int, default=25, help="rows in the table (default 25)")
    p.add_argument("--plot", metavar="FILE", help="also write the figure (PNG/SVG/PDF by extension)")


def run(args: argparse.Namespace) -> int:
    """Print the table (and write the figure); 2 on bad options.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``lam`` (E_inf/E0), ``Lam`` (L/l), ``points`` (rows, >= 2) and
        ``plot`` (figure file or None).

    Returns
    -------
    int
        0.

    Raises
    ------
    GvfitError
        When ``--points`` is below 2 or the figure's extension is not a format matplotlib
        writes (printed by :func:`gvfit.cli.main`, exit 2).
    """
    import numpy as np

    import gvfit.model as m

    if args.points < 2:
        raise GvfitError(f"--points must be >= 2, got {args.points}")
    if args.plot:
        from matplotlib.backend_bases import FigureCanvasBase

        kinds = FigureCanvasBase.get_supported_filetypes()
        ext = args.plot.rsplit(".", 1)[-1].lower() if "." in args.plot else ""
        if ext not in kinds:
            raise GvfitError(
                f"--plot {args.plot!r}: unknown figure format {ext!r}; use one of {', '.join(sorted(kinds))}"
            )
    lam, Lam = args.lam, args.Lam
    sc = m.scales(lam, Lam)
    top = float(sc.w_inf)
    # levels evenly spaced in log w between w0 and w_inf: a fixed-grip experiment sets w
    r = np.exp(np.linspace(0.0, np.log(top), args.points + 2)[1:-1])
    nu = m.nu_of_w(r, lam, Lam)
    if np.isinf(lam):
        print(f"exact model in the Kelvin-Voigt limit (lam = inf), Lam = {Lam:g}: no velocity jump")
        print(f"  energy levels (w/w0):  w0 = 1   w_inf = Lam = {top:.6g}  (no w_c plateau)")
    else:
        print(f"exact Zener model, lam = {lam:g}, Lam = {Lam:g}")
        print(f"  energy levels (w/w0):  w0 = 1   w_c = lam = {float(sc.w_c):.6g}   w_inf = {top:.6g}")
        print(
            f"  velocity scales (V/V0): V0 = 1   sqrt(lam) = {float(sc.V_jump_start):.6g}   "
            f"sqrt(Lam) = {float(sc.V_jump_end):.6g}   high-velocity onset = {float(sc.V_high_onset):.6g}"
        )
        verdict = "a velocity jump" if sc.has_jump else "no velocity jump (needs (lam-1)/sqrt(lam Lam) << 1)"
        print(
            f"  jump criterion (lam-1)/sqrt(lam Lam) = {float(sc.jump_criterion):.3g}: {verdict} "
            f"(plateau {max(float(sc.plateau_decades), 0.0):.2f} decades of velocity)"
        )
    print(f"{'w/w0':>14} {'V/V0':>14}")
    for ri, ni in zip(r, nu, strict=True):
        print(f"{ri:14.6g} {ni:14.6g}")
    if args.plot:
        _plot(args.plot, lam, Lam, sc)
        print(f"wrote {args.plot}")
    return 0


def _plot(path: str, lam: float, Lam: float, sc: Any) -> None:
    import matplotlib
    import numpy as np

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import gvfit.model as m

    nu = np.logspace(-3, np.log10(float(sc.V_high_onset) if np.isfinite(sc.V_high_onset) else 1e8) + 2, 800)
    w = m.w_ratio(nu, lam, Lam)
    fig, ax = plt.subplots(figsize=(5, 4), layout="constrained")
    ax.loglog(w, nu, color="k")
    for level, name in ((1.0, "$w_0$"), (float(sc.w_c), "$w_c$"), (float(sc.w_inf), r"$w_\infty$")):
        ax.axvline(level, ls="--", lw=0.8, color="tab:red" if name == "$w_c$" else "0.5")
        ax.annotate(name, (level, nu[-1]), ha="center", va="bottom", fontsize=9)
    for v in (1.0, float(sc.V_jump_start), float(sc.V_jump_end)):
        ax.axhline(v, ls=":", lw=0.8, color="0.5")
    ax.set_xlabel("$w/w_0$")
    ax.set_ylabel("$V/V_0$")
    ax.set_title(rf"exact Zener model, $\lambda$={lam:g}, N={Lam:g}")
    fig.savefig(path)
    plt.close(fig)
