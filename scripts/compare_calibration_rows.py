"""Compare two lab-calibration runs seed by seed (same seeds, e.g. two versions of the code).

    python scripts/compare_calibration_rows.py reports/benchmarks/fit_calibration_lab.json \
        reports/benchmarks/fit_calibration_fresh_control.json

Prints, over the seeds both files hold, how often the scene chosen is the same and, for G_c,
V1 and V2, the largest |ln| change of the median and the largest relative change of the 68 %
interval's width in ln: differences at the size of the Monte-Carlo error mean the same answers.
"""

from __future__ import annotations

import json
import math
import sys


def _rows(path: str) -> dict[tuple[str, int], dict]:
    with open(path) as f:
        return {(r["scene_data"], r["seed"]): r for r in json.load(f)["rows"]}


def _width(row: dict, q: str) -> float:
    lo, hi = row[q]["ci68"]
    return math.log(hi / lo)


def main(old_path: str, new_path: str) -> None:
    old, new = _rows(old_path), _rows(new_path)
    keys = sorted(set(old) & set(new))
    same = sum(old[k]["scene_chosen"] == new[k]["scene_chosen"] for k in keys)
    print(f"{len(keys)} common sets; same scene chosen in {same}")
    for data in sorted({k[0] for k in keys}):
        ks = [k for k in keys if k[0] == data]
        n_same = sum(old[k]["scene_chosen"] == new[k]["scene_chosen"] for k in ks)
        print(f"  {data}: {len(ks)} sets, same scene in {n_same}")
    for q in ("G_c", "V1", "V2"):
        pairs = [(old[k], new[k]) for k in keys if (old[k][q] or {}).get("ci68") and (new[k][q] or {}).get("ci68")]
        dm = max(abs(math.log(n[q]["median"] / o[q]["median"])) for o, n in pairs)
        dw = max(abs(_width(n, q) / _width(o, q) - 1) for o, n in pairs)
        print(f"{q:4s} (n {len(pairs)}): max |d ln median| {dm:.4f}   max |68 % width ratio - 1| {dw:.3f}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
