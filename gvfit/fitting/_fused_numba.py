"""numba source of the fused log-posterior (imported only by :mod:`gvfit.fitting.fused`).

One loop over the rows (walkers) and, inside it, over the data points: the support check,
the map to (G0, V0, lam, Lam) or (G_c, V1, V2), the model (:func:`gvfit.model._numba_kernels.w_point`,
the compiled point kernel of ``w_ratio``, or the scaling-limit closed form of
:func:`gvfit.model.scaling.g_ratio_limit`), the noise model and the prior factor, with the
arithmetic of :class:`gvfit.fitting.fused.FusedLogPosterior` (the numpy version) in the same
order. Returns a status: 0 ok; 1 some in-support row has an input outside the model's domain
(the caller then runs the numpy version, which raises the model's documented error).
"""

from __future__ import annotations

import math
import os
import types
from typing import Any

import numpy as np
from numba import config, njit, prange

from gvfit.model import _numba_kernels
from gvfit.model._kernel import watch_sources
from gvfit.model._numba_kernels import _bad, pos_pair, slope_from_roots, w_from_roots, w_point

_LN10 = math.log(10.0)

_config: Any = config  # its settings are set at numba's import: no static attributes
if os.environ.get("NUMBA_THREADING_LAYER") is None and str(_config.THREADING_LAYER).lower() == "default":
    # numba's default on Linux is GNU OpenMP when it is installed, and GNU OpenMP terminates a
    # process forked after it ran threads (a lab script's multiprocessing pool after a large
    # fit): ask for a fork-safe layer (TBB when installed, else numba's workqueue, whose one
    # caller at a time gvfit.fitting.sampling ensures). Set before any parallel code runs;
    # NUMBA_THREADING_LAYER, or a layer the user chose, is left as it is.
    _config.THREADING_LAYER = "forksafe"


@njit(error_model="numpy", inline="always")
def _logaddexp0(a: float) -> float:
    """numpy.logaddexp(0, a)."""
    if a == 0.0:
        return math.log(2.0)
    if a > 0.0:
        return a + math.log1p(math.exp(-a))
    return math.log1p(math.exp(a))


@njit(inline="always")
def _any_set(status):  # type: ignore[no-untyped-def]
    """Whether any walker's flag is set.

    A loop, not ``status.any()``, whose compiled form keeps numba's array-math module in the
    cached block's environment (loading the cache then imports it, and with it scipy.linalg
    for numba's BLAS check, ~0.1 s per process).
    """
    for v in status:
        if v:
            return True
    return False


@njit(error_model="numpy", inline="always")
def _t_of_lg(lg: float) -> float:
    """coords.t_of_log10_lam."""
    return lg + math.log10(-math.expm1(-lg * _LN10))


NORM_CHUNK = 8
"""Points whose variance ratios are multiplied before one logarithm (errors in variables)."""


@njit(error_model="numpy")
def _eiv_lp(full, V, lnG, u2, has_u2, uV2, var_min, V0, lam, Lam, lnG0, V1, V2, r, lnGc, sig2, sv2, extra, buf):  # type: ignore[no-untyped-def]
    """(log-posterior, status) with errors in variables: variance u2 + sigma^2 + k^2 (uV2 + sigma_V^2).

    k = d ln G / d ln V as in :meth:`gvfit.fitting.likelihood.Objective._variance`, analytic: from
    the roots that give w in scene "full" (:func:`gvfit.model._numba_kernels.slope_from_roots`),
    of the closed form in scene "limit" (:func:`gvfit.model.scaling.slope_limit_unchecked`).
    ``buf`` (3 x points,) is scratch space: the roots (or G/G_c) and the slopes go through it in
    tight loops that vectorise, the logarithms after them.
    """
    n = V.shape[0]
    b0 = buf[:n]
    b1 = buf[n : 2 * n]
    b2 = buf[2 * n : 3 * n]
    status = 0
    if full:  # both roots once, for w and its slope (w_point, gradient_point's d_ln_nu)
        s = 1.0 / (lam - 1.0)
        rL = math.sqrt(Lam)
        irL = 1.0 / rL
        lb = 1.0 / math.sqrt(lam)
        for j in range(n):
            nu = V[j] / V0
            status |= _bad(nu, lam, Lam)
            b0[j], b1[j] = pos_pair(nu, nu * irL, s, lb)
        for j in range(n):
            nu = V[j] / V0
            xi1, y = b0[j], b1[j]
            b2[j] = slope_from_roots(nu, Lam, s, xi1, y)
            b0[j] = w_from_roots(nu, lam, Lam, rL, s, xi1, y)
    else:  # G/G_c and its slope (gvfit.model.scaling.slope_limit_unchecked), same arithmetic
        for j in range(n):
            a = V[j] / V1
            b = V[j] / V2
            S = math.sqrt(1.0 + 4.0 * a * a)
            T = math.sqrt(b * b + 4.0)
            p = 2.0 * a / (1.0 + S)
            X = 2.0 / (b + T)
            q = a * r * p / X
            dp, dX, dq = p / S, -X * b / T, q * (1.0 + 1.0 / S + b / T)
            inner = a + q + r * X
            N = p * inner
            inner_d = a + a * r * r + q + r * X
            D = p * inner_d + r * r
            b0[j] = r * r * (N / D) ** 2
            dN = dp * inner + p * (a + dq + r * dX)
            dD = dp * inner_d + p * (a + a * r * r + dq + r * dX)
            b2[j] = 2.0 * (dN / N - dD / D)
        lnG0 = lnGc
    for j in range(n):
        b0[j] = math.log(b0[j])
    ssq = 0.0
    for j in range(n):
        e = lnG[j] - (lnG0 + b0[j])
        k = b2[j]
        var = (u2[j] if has_u2 else 0.0) + sig2 + k * k * (uV2[j] + sv2)
        ssq += e * e / var
        b1[j] = var / var_min[j]
    # sum of ln(var/var_min) as one logarithm per NORM_CHUNK points: each ratio is >= 1 and,
    # with the default bounds, below ~1e11, so a chunk's product stays inside the double
    # range; a chunk whose product does not (bounds widened by the user) takes its logarithms
    # one by one
    norm = 0.0
    for j0 in range(0, n, NORM_CHUNK):
        j1 = min(j0 + NORM_CHUNK, n)
        prod = 1.0
        for j in range(j0, j1):
            prod *= b1[j]
        if prod < 1e300:
            norm += math.log(prod)
        else:
            for j in range(j0, j1):
                norm += math.log(b1[j])
    lp = -0.5 * (ssq + max(norm, 0.0)) + extra
    if math.isfinite(lp):
        return lp, status
    return -np.inf, status


@njit(error_model="numpy", inline="always")
def _row_lp(
    th,
    lower,
    upper,
    full,
    j_lam,
    lam_fixed,
    lg_lam_fixed,
    j_sigma,
    sigma_fixed,
    bounds,
    max_lam_width,
    V,
    lnG,
    u2,
    has_u2,
    var_min,
    dof,
    noise_c,
    uV2,
    buf,
):  # type: ignore[no-untyped-def]
    """(log-posterior, status) of one row ``th`` (k,); ``buf`` (3 x points,) is scratch space.

    ``noise_c`` = (errors in variables 0/1, column of log10 sigma_total (V_share next), log10
    bounds of sigma and of sigma_V); ``uV2`` the file's u_lnV^2 per point (errors in variables).
    """
    k = th.shape[0]
    n = V.shape[0]
    g0lo, g0hi, v0lo, v0hi, lmlo, lmhi, Llo, Lhi = (
        bounds[0],
        bounds[1],
        bounds[2],
        bounds[3],
        bounds[4],
        bounds[5],
        bounds[6],
        bounds[7],
    )
    status = 0
    for c in range(k):
        x = th[c]
        if not (x >= lower[c] and x <= upper[c]):
            return -np.inf, 0
    gc, v1, v2 = th[0], th[1], th[2]
    extra = 0.0
    V0 = Lam = lam = lnG0 = r = V1 = V2 = lnGc = 0.0
    if full:
        if j_lam >= 0:
            t = th[j_lam]
            lg_lam = _logaddexp0(t * _LN10) / _LN10
            lam = 1.0 + 10.0**t
        else:
            lg_lam = lg_lam_fixed
            lam = lam_fixed
        lg_g0 = gc - lg_lam
        lg_v0 = v1 - lg_lam / 2
        lg_L = lg_lam + 2.0 * (v2 - v1)
        if not (lg_g0 >= g0lo and lg_g0 <= g0hi and lg_v0 >= v0lo and lg_v0 <= v0hi and lg_L >= Llo and lg_L <= Lhi):
            return -np.inf, 0
        V0 = 10.0**lg_v0
        Lam = 10.0**lg_L
        lnG0 = math.log(10.0**lg_g0)
    else:
        d = 2.0 * (v2 - v1)
        lg_hi = min(min(min(lmhi, gc - g0lo), 2 * (v1 - v0lo)), Lhi - d)
        lg_lo = max(max(max(lmlo, gc - g0hi), 2 * (v1 - v0hi)), Llo - d)
        t_lo = _t_of_lg(max(lg_lo, 1e-300))
        t_hi = _t_of_lg(max(lg_hi, 1e-300))
        if not (t_hi > t_lo):
            return -np.inf, 0
        extra = math.log(min(max((t_hi - t_lo) / max_lam_width, 0.0), 1.0))
        V1 = 10.0**v1
        V2 = 10.0**v2
        r = V2 / V1
        lnGc = math.log(10.0**gc)
    eiv = noise_c[0] > 0.0
    sv2 = 0.0
    if eiv:  # the noise pair (coords.noise_of_pair), within the bounds of sigma and sigma_V
        jp = int(noise_c[1])
        y2 = th[jp + 1]
        lg_s = th[jp] - _logaddexp0(2.0 * y2 * _LN10) / (2.0 * _LN10)
        lg_sv = lg_s + y2
        if not (lg_s >= noise_c[2] and lg_s <= noise_c[3] and lg_sv >= noise_c[4] and lg_sv <= noise_c[5]):
            return -np.inf, 0
        sg = 10.0**lg_s
        sig2 = sg * sg
        sv = 10.0**lg_sv
        sv2 = sv * sv
    elif j_sigma >= 0:
        sg = 10.0 ** th[j_sigma]
        sig2 = sg * sg
    else:
        sig2 = sigma_fixed * sigma_fixed
    if eiv:
        return _eiv_lp(
            full, V, lnG, u2, has_u2, uV2, var_min, V0, lam, Lam, lnG0, V1, V2, r, lnGc, sig2, sv2, extra, buf
        )
    # the model row first, in tight loops as in log_w_rows (they vectorise)
    if full:
        for j in range(n):
            nu = V[j] / V0
            status |= _bad(nu, lam, Lam)
            buf[j] = w_point(nu, lam, Lam)
        for j in range(n):
            buf[j] = lnG[j] - (lnG0 + math.log(buf[j]))
    else:
        for j in range(n):
            a = V[j] / V1
            b = V[j] / V2
            p = 2.0 * a / (1.0 + math.sqrt(1.0 + 4.0 * a * a))
            X = 2.0 / (b + math.sqrt(b * b + 4.0))
            q = a * r * p / X
            N = p * (a + q + r * X)
            D = p * (a + a * r * r + q + r * X) + r * r
            buf[j] = r * r * (N / D) ** 2
        for j in range(n):
            buf[j] = lnG[j] - (lnGc + math.log(buf[j]))
    ssq = 0.0
    norm = 0.0
    if has_u2:
        for j in range(n):
            var = u2[j] + sig2
            z2 = buf[j] * buf[j] / var
            if dof > 0.0:
                z2 = (dof + 1.0) * math.log1p(z2 / dof)
            ssq += z2
            norm += math.log(var / var_min[j])
    else:
        norm = n * math.log(sig2 / var_min[0])
        if dof > 0.0:
            for j in range(n):
                ssq += (dof + 1.0) * math.log1p(buf[j] * buf[j] / sig2 / dof)
        else:
            for j in range(n):
                ssq += buf[j] * buf[j]
            ssq = ssq / sig2
    lp = -0.5 * (ssq + max(norm, 0.0)) + extra
    if math.isfinite(lp):
        return lp, status
    return -np.inf, status


@njit(cache=True, error_model="numpy")
def fused_log_posterior(
    theta,
    lower,
    upper,
    full,
    j_lam,
    lam_fixed,
    lg_lam_fixed,
    j_sigma,
    sigma_fixed,
    bounds,
    max_lam_width,
    V,
    lnG,
    u2,
    has_u2,
    var_min,
    dof,
    noise_c,
    uV2,
    out,
):  # type: ignore[no-untyped-def]
    """Fill ``out`` (rows,) with the log-posterior of each row of ``theta``; return a status."""
    n_rows = theta.shape[0]
    status = 0
    buf = np.empty(3 * V.shape[0])  # 3 rows of scratch: the errors-in-variables pass uses all
    for i in range(n_rows):
        lp, st = _row_lp(
            theta[i],
            lower,
            upper,
            full,
            j_lam,
            lam_fixed,
            lg_lam_fixed,
            j_sigma,
            sigma_fixed,
            bounds,
            max_lam_width,
            V,
            lnG,
            u2,
            has_u2,
            var_min,
            dof,
            noise_c,
            uV2,
            buf,
        )
        out[i] = lp
        status |= st
    return 1 if status else 0


def _de_block(
    x,
    lp,
    acc,
    chain,
    lps,
    mov0,
    mov1,
    jj0,
    g0,
    jit0,
    lu0,
    jj1,
    g1,
    jit1,
    lu1,
    red_col,
    red_lam,
    red_u,
    red_lu,
    box_lo,
    box_hi,
    lower,
    upper,
    full,
    j_lam,
    lam_fixed,
    lg_lam_fixed,
    j_sigma,
    sigma_fixed,
    bounds,
    max_lam_width,
    V,
    lnG,
    u2,
    has_u2,
    var_min,
    dof,
    noise_c,
    uV2,
):  # type: ignore[no-untyped-def]
    """Advance the walkers ``x`` (nw, k) / ``lp`` (nw,) through one block of steps in place.

    The loop of :func:`gvfit.fitting.sampling._de_block_python` with the same random numbers
    (drawn by the caller): for step i, a prior redraw of column ``red_col[i]`` (-1: none;
    ``red_lam[i]``: the column is t and its interval is the one the bounds allow) with
    uniforms ``red_u``/``red_lu`` (consumed in order), then the two half-steps of the DE move
    (movers ``mov0``/``mov1``, partners ``jj``, scale ``g``, ``jitter``, ln acceptance
    uniforms ``lu``). Fills ``chain`` (nb, nw, k) and ``lps`` (nb, nw), adds accepted moves
    to ``acc``. Returns 0, or 1 when an in-support proposal had an input outside the model's
    domain (the caller then reruns the block in numpy, which raises the model's error).
    """
    nb = chain.shape[0]
    nw, k = x.shape
    # scratch per walker (rows of one loop are independent: prange may run them in threads)
    bufs = np.empty((nw, 3 * V.shape[0]))  # 3 rows of scratch per walker (errors in variables)
    props = np.empty((nw, k))
    status = np.zeros(nw, dtype=np.int8)
    g0lo, g0hi, v0lo, v0hi, lmlo, lmhi, Llo, Lhi = (
        bounds[0],
        bounds[1],
        bounds[2],
        bounds[3],
        bounds[4],
        bounds[5],
        bounds[6],
        bounds[7],
    )
    r = 0
    for i in range(nb):
        col = red_col[i]
        if col >= 0:
            for w in prange(nw):
                prop = props[w]
                buf = bufs[w]
                for c in range(k):
                    prop[c] = x[w, c]
                if red_lam[i]:
                    gc, v1, v2 = x[w, 0], x[w, 1], x[w, 2]
                    d = 2 * (v2 - v1)
                    lg_hi = min(min(min(lmhi, gc - g0lo), 2 * (v1 - v0lo)), Lhi - d)
                    lg_lo = max(max(max(lmlo, gc - g0hi), 2 * (v1 - v0hi)), Llo - d)
                    t_lo = _t_of_lg(max(lg_lo, 1e-300))
                    t_hi = _t_of_lg(max(lg_hi, 1e-300))
                    prop[col] = t_lo + (t_hi - t_lo) * red_u[r, w]
                else:
                    prop[col] = box_lo[col] + (box_hi[col] - box_lo[col]) * red_u[r, w]
                new, st = _row_lp(
                    prop,
                    lower,
                    upper,
                    full,
                    j_lam,
                    lam_fixed,
                    lg_lam_fixed,
                    j_sigma,
                    sigma_fixed,
                    bounds,
                    max_lam_width,
                    V,
                    lnG,
                    u2,
                    has_u2,
                    var_min,
                    dof,
                    noise_c,
                    uV2,
                    buf,
                )
                if st:
                    status[w] = 1
                elif red_lu[r, w] < new - lp[w]:
                    x[w, col] = prop[col]
                    lp[w] = new
            if _any_set(status):
                return 1
            r += 1
        for h in range(2):
            mov = mov0 if h == 0 else mov1
            jj = jj0 if h == 0 else jj1
            g = g0 if h == 0 else g1
            jit = jit0 if h == 0 else jit1
            lu = lu0 if h == 0 else lu1
            for m in prange(mov.shape[0]):
                w = mov[m]
                prop = props[w]
                buf = bufs[w]
                a, b = jj[i, m, 0], jj[i, m, 1]
                for c in range(k):
                    prop[c] = x[w, c] + g[i, m] * (x[a, c] - x[b, c]) + jit[i, m, c]
                new, st = _row_lp(
                    prop,
                    lower,
                    upper,
                    full,
                    j_lam,
                    lam_fixed,
                    lg_lam_fixed,
                    j_sigma,
                    sigma_fixed,
                    bounds,
                    max_lam_width,
                    V,
                    lnG,
                    u2,
                    has_u2,
                    var_min,
                    dof,
                    noise_c,
                    uV2,
                    buf,
                )
                if st:
                    status[w] = 1
                elif lu[i, m] < new - lp[w]:
                    for c in range(k):
                        x[w, c] = prop[c]
                    lp[w] = new
                    acc[w] += 1.0
            if _any_set(status):
                return 1
        for w in range(nw):
            for c in range(k):
                chain[i, w, c] = x[w, c]
            lps[i, w] = lp[w]
    return 0


def _renamed(f: Any, name: str) -> Any:
    """``f`` under another name.

    numba keys its disk cache by the function's qualified name (and line), so two dispatchers
    of one function with different flags need two names.
    """
    return types.FunctionType(f.__code__.replace(co_name=name, co_qualname=name), f.__globals__, name)


de_block = njit(cache=True, error_model="numpy")(_de_block)
de_block_threads = njit(cache=True, error_model="numpy", parallel=True)(_renamed(_de_block, "_de_block_threads"))
"""The same loop with each half-step's moving walkers (and each redraw's walkers) spread over
threads: every walker's proposal reads only the other half's walkers and its own random
numbers, drawn before the block, so the chain is the same as :data:`de_block`'s."""


# both inline the model's point kernel: their disk cache must go stale when its source changes
watch_sources(fused_log_posterior, _numba_kernels)
watch_sources(de_block, _numba_kernels)
watch_sources(de_block_threads, _numba_kernels)
