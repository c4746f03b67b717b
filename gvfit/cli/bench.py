"""gvfit bench: speed against accuracy, stability maps, asymptotes, fitting strategies.

Writes charts (PNG) and tables (JSON) into --out, with the machine described and the exact
command recorded. --quick uses small sizes so it finishes in a few minutes on 2 cores; the
full run is what reports/benchmarks/ holds. All fitting studies use SYNTHETIC data.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

PARTS = ("model", "startup", "sampler", "stability", "asymptotes", "fit", "lattice")
FIT_PARTS = ("fit-strategies", "fit-situations", "fit-growth", "fit-ladder")


def add_parser(sub: Any) -> None:
    """Register ``gvfit bench``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "bench",
        help="benchmarks: speed vs accuracy, stability maps, asymptotes",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--quick", action="store_true", help="small sizes: a few minutes on 2 cores")
    p.add_argument(
        "--only",
        nargs="+",
        choices=PARTS + FIT_PARTS,
        default=None,
        help="run only these parts ('fit' = all four fit-* parts)",
    )


def _write(path: Path, obj: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(obj, indent=1, default=float) + "\n")
    tmp.replace(path)


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark parts; print and write their figures into ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit bench`` (``out``, ``quick``, ``only``).

    Returns
    -------
    int
        0 (a benchmark records its figures; it does not judge them).
    """
    from gvfit.bench import charts, model_speed, sampler_baseline, stability
    from gvfit.bench.machine import describe, format_machine

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    parts = args.only or [p for p in PARTS if p != "fit" or _fit_available()]
    machine = describe()
    command = "gvfit " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    print(format_machine(machine))
    _write(out / "machine.json", {"machine": machine, "command": command})
    quick = args.quick

    if "model" in parts:
        n_time, n_acc, reps = (2 * 10**5, 150, 5) if quick else (10**6, 1500, 7)
        print(f"\n== model evaluation: speed vs accuracy ({n_time} points, median of {reps} repeats) ==")
        print(f"kernel: {__import__('gvfit.model', fromlist=['kernel_status']).kernel_status()}")
        rows, ratios = model_speed.evaluate_methods(n_time, n_acc, repeats=reps)
        print(model_speed.format_table(rows, ratios))
        call_size = model_speed.call_size_study(reps, inner=500 if quick else 2000)
        print(model_speed.format_call_size(call_size))
        inverse = model_speed.inverse_and_gradient_study(2 * 10**4 if quick else 2 * 10**5, reps)
        print("nu_of_w and log_gradient against w_ratio, same points:")
        print(model_speed.format_inverse(inverse))
        _write(
            out / "model_speed_accuracy.json",
            {
                "command": command,
                "machine": machine,
                "load_average": _load(),
                "repeats": reps,
                "statistic": "median of repeats (min and max recorded)",
                "kernel": __import__("gvfit.model", fromlist=["kernel_status"]).kernel_status(),
                "rows": model_speed.as_records(rows),
                "ratios": ratios,
                "call_size": call_size,
                "inverse_and_gradient": inverse,
                "domain": {
                    "nu": model_speed.NU_RANGE,
                    "lam": model_speed.LAM_RANGE,
                    "Lam": model_speed.LAM_BIG_RANGE,
                    "kelvin_voigt_fraction": 0.1,
                },
            },
        )
        charts.speed_accuracy_chart(
            out / "model_speed_accuracy.png",
            [r.method for r in rows],
            [r.seconds_per_point * 1e9 for r in rows],
            [r.max_rel_error_w for r in rows],
            median_error=[r.median_rel_error_w for r in rows],
            xlabel="time per point of w_ratio [ns]",
            ylabel="max relative error of w/w0 vs mpmath",
            title=f"model evaluation over the documented domain ({rows[0].n_accuracy} reference points)",
        )

    if "startup" in parts:
        reps = 3 if quick else 11
        print(f"\n== start-up in fresh processes (median of {reps}, interleaved) ==")
        st = model_speed.startup_study(reps)
        print(model_speed.format_startup(st))
        _write(
            out / "startup.json",
            {
                "command": command,
                "machine": machine,
                "load_average": _load(),
                "statistic": "median of interleaved repeats of CPU (user + system) "
                "and wall seconds per fresh process (min and max recorded)",
                "seconds": st,
            },
        )

    if "sampler" in parts:
        reps = 3 if quick else 5
        print(f"\n== full fit against the sampler baselines (ESS/s, median of {reps}, SYNTHETIC data) ==")
        res = sampler_baseline.compare(reps)
        print(sampler_baseline.format_compare(res))
        _write(out / "sampler_baseline.json", {"command": command, "machine": machine, "load_average": _load(), **res})

    if "stability" in parts:
        n_nu, n_lam = (27, 19) if quick else (53, 37)
        smap = stability.stability_map(n_nu, n_lam, (1.0, 1e6, 1e14))
        print("\n== stability map: fraction of (nu, lam) grid where each method fails ==")
        summary = {}
        for meth, codes in smap.codes.items():
            fr = {
                f"Lam=1e{int(round(__import__('math').log10(L)))}": float((codes[j] != 0).mean())
                for j, L in enumerate(smap.Lam_values)
            }
            summary[meth] = fr
            print(f"  {meth:<8} " + "  ".join(f"{k}: {v:6.1%}" for k, v in fr.items()))
        _write(
            out / "stability_map.json",
            {
                "command": command,
                "fail_rtol": stability.FAIL_RTOL,
                "failure_fraction": summary,
                "log10_nu": smap.log10_nu.tolist(),
                "log10_lam_minus_1": smap.log10_lam_minus_1.tolist(),
                "Lam": list(smap.Lam_values),
                "codes": {k: v.tolist() for k, v in smap.codes.items()},
            },
        )
        charts.stability_chart(out / "stability_map.png", smap)

    if "asymptotes" in parts:
        figs, curves = stability.asymptote_study(n=200 if quick else 800)
        print("\n== asymptotic forms: where they are safe and what they buy (lam=1e3, Lam=1e9) ==")
        for f in figs:
            print(
                f"  {f.name:<30} safe (rel err <= {f.target:g}) for {f.safe_rule}; "
                f"{f.seconds_per_point_asymptote * 1e9:.1f} ns/point vs exact {f.seconds_per_point_exact * 1e9:.1f}"
                f" ({f.seconds_per_point_exact / f.seconds_per_point_asymptote:.1f}x faster)"
            )
        _write(out / "asymptotes.json", {"command": command, "rows": [f.__dict__ for f in figs], "curves": curves})
        charts.asymptote_chart(out / "asymptotes.png", curves, figs[0].target)

    if "lattice" in parts:
        from gvfit.bench import lattice

        lattice.run(out, quick, command, machine, _write)

    fit_parts = tuple(p.removeprefix("fit-") for p in FIT_PARTS if "fit" in parts or p in parts)
    if fit_parts:
        from gvfit.bench import fitting_bench

        fitting_bench.run(out, quick=quick, command=command, machine=machine, parts=fit_parts)
    print(f"\nwrote results to {out}/")
    return 0


def _load() -> list[float] | None:
    """1, 5 and 15 minute load averages when the run was recorded (the machine is shared)."""
    try:
        import os

        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def _fit_available() -> bool:
    import importlib.util

    return importlib.util.find_spec("gvfit.bench.fitting_bench") is not None
