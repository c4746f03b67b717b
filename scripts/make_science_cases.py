"""Reference values for the plateau, the far-rear tip fields and the glassy onset (mpmath, 60 digits).

Writes ``tests/cases/science_mpmath.json``. Independent of gvfit: the cubic's roots come
from ``mpmath.polyroots``, w(nu) from Supplement Theorem 1, the derivatives in ln nu from
``mpmath.diff`` and the roots of the conditions from ``mpmath.findroot``.

* ``plateau``: the flattest point of ln w against ln nu, d^2 ln w/d(ln nu)^2 = 0 between the
  two maxima of the log-slope: nu, w/w0 and the slope there.
* ``far_rear``: Psi_soft and Psi_hard of a long element far behind the tip, from Methods
  Eqs. Psi-LongRear and solutions-long-rear with exact exponentials.
* ``glassy_onset``: the w/w_c at which Psi_hard of the short element at the tip (chi = 0+,
  Methods Eq. Psi-Short) reaches 3 and 100.

Run: ``python scripts/make_science_cases.py`` (about 20 s).
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath as mp

mp.mp.dps = 60
OUT = Path(__file__).resolve().parents[1] / "tests" / "cases" / "science_mpmath.json"


def roots(nu, lam, Lam):
    s = 1 / (mp.mpf(lam) - 1)
    r = mp.polyroots([1, (1 + s) * nu, -Lam, -s * nu * Lam], maxsteps=200, extraprec=200)
    r = sorted(mp.re(x) for x in r)
    return r  # neg1 < neg2 < 0 < pos


def eps_ratio(nu, lam, Lam):
    s = 1 / (mp.mpf(lam) - 1)
    x1 = roots(nu, lam, 1)[2]
    xL = roots(nu, lam, Lam)[2]
    q = s * Lam / (x1 * xL)
    return (nu * (1 + s + q) + x1 + xL) / (nu * (1 + s * Lam + q) + Lam * x1 + xL)


def ln_w(t, lam, Lam):
    return mp.log(Lam) + 2 * mp.log(eps_ratio(mp.exp(t), lam, Lam))


def plateau(lam, Lam, t_guess):
    lam, Lam = mp.mpf(lam), mp.mpf(Lam)
    t = mp.findroot(lambda u: mp.diff(lambda v: ln_w(v, lam, Lam), u, 2), mp.mpf(t_guess))
    nu = mp.exp(t)
    return {
        "lam": float(lam),
        "Lam": float(Lam),
        "nu": mp.nstr(nu, 20),
        "w_ratio": mp.nstr(mp.exp(ln_w(t, lam, Lam)), 20),
        "slope": mp.nstr(mp.diff(lambda v: ln_w(v, lam, Lam), t, 1), 20),
    }


def far_rear(chi, nu, lam, Lam):
    chi, nu, lam, Lam = (mp.mpf(x) for x in (chi, nu, lam, Lam))
    x1 = roots(nu, lam, 1)[2]
    n1, n2, _ = roots(nu, lam, Lam)
    e = eps_ratio(nu, lam, Lam)
    g1, g2 = -x1 / n1, -x1 / n2
    D = [(g2 + 1) / (g1 * (g2 - g1)), -(g1 + 1) / (g2 * (g2 - g1))]
    C0 = (1 - e) / (Lam - 1) * (lam - 1) * x1 / ((lam - 1) * x1 + nu)
    E = Ed = S = Sd = mp.mpf(0)
    for Di, xi in zip(D, (n1, n2), strict=True):
        ex = mp.exp(-chi / xi)
        a = 1 + nu / ((lam - 1) * xi)
        b = 1 + lam * nu / ((lam - 1) * xi)
        E += C0 * Di * a * ex
        Ed += C0 * Di * a * nu / xi * ex
        S += C0 * Di * b * ex
        Sd += C0 * Di * b * nu / xi * ex
    return {
        "chi": float(chi),
        "nu": float(nu),
        "lam": float(lam),
        "Lam": float(Lam),
        "psi_soft": mp.nstr((lam - 1) / lam * E / abs(Ed), 20),
        "psi_hard": mp.nstr(abs(Sd) / ((lam - 1) * S), 20),
    }


def psi_hard_tip(nu, lam, Lam):
    x1 = roots(nu, lam, 1)[2]
    e = eps_ratio(nu, lam, Lam)
    R = ((lam - 1) * x1 + nu) / ((lam - 1) * x1 + lam * nu)
    return nu / ((lam - 1) * x1) / (e / (1 - e) * R + 1)


def glassy_onset(lam, Lam, level, t_guess):
    lam, Lam = mp.mpf(lam), mp.mpf(Lam)
    t = mp.findroot(lambda u: psi_hard_tip(mp.exp(u), lam, Lam) - level, mp.mpf(t_guess))
    nu = mp.exp(t)
    return {
        "lam": float(lam),
        "Lam": float(Lam),
        "level": level,
        "nu": mp.nstr(nu, 20),
        "w_over_w_c": mp.nstr(Lam * eps_ratio(nu, lam, Lam) ** 2 / lam, 20),
    }


def main() -> None:
    lam = 1000.0
    cases = []
    for crit, tg in ((1e-3, 6.9), (1e-2, 5.76), (0.03, 5.21), (0.1, 4.64)):
        cases.append(plateau(lam, ((lam - 1) / crit) ** 2 / lam, tg))
    cases.append(plateau(1e3, 1e7, 5.8))
    cases.append(plateau(300.0, 1e4, 3.8))
    out = {
        "source": "scripts/make_science_cases.py (mpmath, 60 digits)",
        "plateau": cases,
        "far_rear": [far_rear(-1e4, 0.3, 5.0, 100.0), far_rear(-3e3, 30.0, 1e3, 1e9)],
        "glassy_onset": [glassy_onset(1e3, 1e9, 3.0, 4.7), glassy_onset(1e3, 1e9, 100.0, 8.07)],
    }
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
