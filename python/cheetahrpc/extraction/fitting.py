"""Model fitting of thesis 4.1.2: for a pair (v_i, v_j) the polynomials of degree 0-9 (4.8) and the sums of 1-8
sines (4.9) of v_i as a function of v_j, each with the weighted R^2 of (4.10), and the choice of a candidate.

Models are plain dicts (JSON-ready):
  {"model": "poly",  "degree": D, "params": {"a": [a_0 .. a_D]}, "domain": [lo, hi]}
  {"model": "sines", "degree": D, "params": {"b": [...], "c": [...], "d": [...]}, "domain": [lo, hi]}
"a" are the coefficients of (4.8) in the variable itself (a_n multiplies v_j^n).  A polynomial is evaluated in
the Chebyshev-stable form it was fitted in (v_j mapped from `domain` onto [-1, 1], "a_mapped"), which gives the
same values as "a" without the cancellation a degree-9 power series suffers.  "domain" is the v_j range of the
fitting data.

R^2 (4.10) is computed as 1 - sum w (v - v_hat)^2 / sum w (v - v_bar)^2 with v_bar the weighted mean of the data.
On the data a least-squares model with a constant term was fitted to this equals the printed ratio
sum w (v_hat - v_bar)^2 / sum w (v - v_bar)^2 (explained over total variation); on other data (validation) only the
residual form penalises a wrong model -- the ratio would reward a model whose predictions swing widely.
"""
import math
import warnings

import numpy as np

POLY_DEGREES = range(0, 10)    # (4.8): D in [0, 9]
SINE_TERMS = range(1, 9)       # (4.9): D in [1, 8]
JOINT_TERMS = 3                # sums of up to this many sines have all their frequencies refined together
MAX_FIT_SAMPLES = 600          # nonlinear fits run on at most this many samples (R^2 is on all of them)


# ------------------------------------------------------------------------------------------------ R^2
def weighted_r2(y, y_hat, w):
    """Weighted R^2 (4.10) of predictions y_hat for data y with weights w (residual form, see the module doc).
    NaN when the data have no weighted variation."""
    y, y_hat, w = (np.asarray(a, float) for a in (y, y_hat, w))
    ok = np.isfinite(y) & np.isfinite(y_hat) & np.isfinite(w) & (w > 0)
    if ok.sum() < 2:
        return float("nan")
    y, y_hat, w = y[ok], y_hat[ok], w[ok]
    y_bar = np.sum(w * y) / np.sum(w)
    sst = np.sum(w * (y - y_bar) ** 2)
    if not sst > 1e-300 * max(1.0, np.sum(w)):
        return float("nan")
    return float(1.0 - np.sum(w * (y - y_hat) ** 2) / sst)


def explained_ratio(y, y_hat, w):
    """The ratio as printed in (4.10): sum w (y_hat - y_bar)^2 / sum w (y - y_bar)^2 (for the docs' comparison)."""
    y, y_hat, w = (np.asarray(a, float) for a in (y, y_hat, w))
    y_bar = np.sum(w * y) / np.sum(w)
    return float(np.sum(w * (y_hat - y_bar) ** 2) / np.sum(w * (y - y_bar) ** 2))


# ------------------------------------------------------------------------------------------------ weights
def range_weights(x, bins=20, floor=0.1):
    """Weights by how much of the independent variable's range a sample represents: the range (1st to 99th
    percentile) is cut into `bins` equal bins and every sample of a bin gets 1 / (samples in the bin), so each
    part of the range counts the same however long the exploration dwelt there (a 10 s hold at one command no
    longer outweighs a 3 s hold at another; a uniformly covered variable such as the gait phase keeps equal
    weights).  A bin holding fewer than `floor` times the uniform share is weighted as if it held that share,
    so a handful of outliers in an empty stretch of the range cannot dominate.  Normalised to mean 1; samples
    outside the percentile range fall in the end bins."""
    x = np.asarray(x, float)
    n = x.size
    if n == 0:
        return np.zeros(0)
    lo, hi = np.percentile(x, [1, 99])
    if not hi > lo:
        return np.ones(n)
    idx = np.clip(((x - lo) / (hi - lo) * bins).astype(int), 0, bins - 1)
    counts = np.bincount(idx, minlength=bins).astype(float)
    occupied = np.count_nonzero(counts)
    share = n / max(occupied, 1)
    w = 1.0 / np.maximum(counts[idx], floor * share)
    return w * (n / w.sum())


# ------------------------------------------------------------------------------------------------ models
def _map(x, domain):
    lo, hi = domain
    if not hi > lo:
        return np.zeros_like(np.asarray(x, float))
    return (2.0 * np.asarray(x, float) - (lo + hi)) / (hi - lo)


def evaluate(model, x):
    """The model's prediction at x (array)."""
    x = np.asarray(x, float)
    if model["model"] == "poly":
        cheb = np.asarray(model["params"]["a_mapped"], float)
        return np.polynomial.chebyshev.chebval(_map(x, model["domain"]), cheb)
    if model["model"] == "sines":
        p = model["params"]
        y = np.zeros_like(x)
        for b, c, d in zip(p["b"], p["c"], p["d"]):
            y = y + b * np.sin(c * x + d)
        return y
    raise ValueError(f"unknown model {model['model']!r}")


def n_params(model):
    return model["degree"] + 1 if model["model"] == "poly" else 3 * model["degree"]


def complexity(model):
    """A sort key: fewer parameters first, a polynomial before a sum of sines with as many."""
    return (n_params(model), 0 if model["model"] == "poly" else 1, model["degree"])


def describe(model, var="x"):
    """A short formula, e.g. '-0.0523 x + 0.0011' or '0.0100 sin(12.57 x + 3.00)'."""
    p = model["params"]
    if model["model"] == "poly":
        terms = []
        for n, a in reversed(list(enumerate(p["a"]))):
            terms.append(f"{a:+.4g}" + ("" if n == 0 else f" {var}" + ("" if n == 1 else f"^{n}")))
        s = " ".join(terms)
        return s[1:] if s.startswith("+") else s
    return " + ".join(f"{b:.4g} sin({c:.4g} {var} {'+' if d >= 0 else '-'} {abs(d):.3g})"
                      for b, c, d in zip(p["b"], p["c"], p["d"]))


def fit_polys(x, y, w, degrees=POLY_DEGREES):
    """Weighted least-squares polynomials (4.8) of every degree: a list of models (None where the data have too
    few distinct x for the degree)."""
    x, y, w = (np.asarray(a, float) for a in (x, y, w))
    domain = [float(x.min()), float(x.max())]
    xm = _map(x, domain)
    distinct = np.unique(np.round(xm, 9)).size
    out = []
    Vmax = np.polynomial.chebyshev.chebvander(xm, max(degrees))
    G_all = Vmax.T @ (Vmax * w[:, None])   # Chebyshev on [-1, 1]: well conditioned up to degree 9
    r_all = Vmax.T @ (w * y)
    for D in degrees:
        if D >= distinct:
            out.append(None)
            continue
        G = G_all[: D + 1, : D + 1].copy()
        G[np.diag_indices_from(G)] += 1e-12 * float(np.trace(G)) / (D + 1)
        try:
            cheb = np.linalg.solve(G, r_all[: D + 1])
        except np.linalg.LinAlgError:
            out.append(None)
            continue
        # The coefficients of (4.8) in x itself: Chebyshev in the mapped variable -> power series in x.
        power_m = np.polynomial.chebyshev.cheb2poly(cheb)
        lo, hi = domain
        s, o = (2.0 / (hi - lo), -(lo + hi) / (hi - lo)) if hi > lo else (0.0, 0.0)
        a = np.polynomial.polynomial.polyval(np.polynomial.Polynomial([o, s]), power_m).coef \
            if D > 0 else np.asarray(power_m)
        a = np.concatenate([a, np.zeros(D + 1 - a.size)])[: D + 1]
        out.append({"model": "poly", "degree": D, "domain": domain,
                    "params": {"a": [float(v) for v in a], "a_mapped": [float(v) for v in cheb]}})
    return out


def _sines(x, theta):
    b, c, d = theta[0::3], theta[1::3], theta[2::3]
    return np.sum(b[None, :] * np.sin(np.outer(x, c) + d[None, :]), axis=1)


class _Periodogram:
    """The frequency grid's sines and cosines at the samples, computed once per fit: each new term's search is
    then a few matrix-vector products."""

    def __init__(self, x, w, freqs):
        self.freqs = freqs
        self.S = np.sin(np.outer(freqs, x))          # [F, N]
        self.C = np.cos(np.outer(freqs, x))
        self.ww = w / w.sum()
        self.Sss, self.Scc, self.Ssc = (self.S * self.S) @ self.ww, (self.C * self.C) @ self.ww, \
            (self.S * self.C) @ self.ww

    def best_term(self, r):
        """The grid frequency c (0 included: a constant) whose weighted least-squares sine/cosine pair removes
        most of the residual r; returns (b, c, d) of b sin(c x + d)."""
        Sr, Cr = self.S @ (self.ww * r), self.C @ (self.ww * r)
        Sss, Scc, Ssc = self.Sss, self.Scc, self.Ssc
        det = Sss * Scc - Ssc ** 2
        good = det > 1e-12
        safe = np.where(good, det, 1.0)
        alpha = np.where(good, (Scc * Sr - Ssc * Cr) / safe, 0.0)     # sin coefficient
        beta = np.where(good, (Sss * Cr - Ssc * Sr) / safe, 0.0)      # cos coefficient
        gain = alpha * Sr + beta * Cr
        # c = 0: a constant (sin 0 = 0, cos 0 = 1): b sin(d) with d = pi/2.
        zero = self.freqs == 0
        if zero.any():
            gain = np.where(zero, Cr ** 2 / np.maximum(Scc, 1e-300), gain)
            beta = np.where(zero, Cr / np.maximum(Scc, 1e-300), beta)
            alpha = np.where(zero, 0.0, alpha)
        k = int(np.argmax(gain))
        a, bc = alpha[k], beta[k]              # a sin + bc cos = b sin(c x + d)
        return float(math.hypot(a, bc)), float(self.freqs[k]), float(math.atan2(bc, a))


def _amplitudes(x, y, sw, c):
    """For fixed frequencies c the sum of sines is linear in (alpha_k, beta_k) of alpha sin(c x) + beta cos(c x):
    their weighted least-squares values, as (b, d) of b sin(c x + d), and the weighted residual."""
    A = np.hstack([np.sin(np.outer(x, c)), np.cos(np.outer(x, c))])
    Aw = A * (sw * sw)[:, None]
    G = A.T @ Aw
    # Normal equations with a tiny ridge (a c = 0 term's sine column is zero; two equal frequencies are
    # collinear): far cheaper here than an SVD, and exact enough for a fit judged by its R^2.
    G[np.diag_indices_from(G)] += 1e-10 * max(1.0, float(np.trace(G)) / G.shape[0])
    coef = np.linalg.solve(G, Aw.T @ y)
    D = c.size
    alpha, beta = coef[:D], coef[D:]
    return np.hypot(alpha, beta), np.arctan2(beta, alpha), (y - A @ coef) * sw


def _refine(x, y, w, theta, max_nfev, free=None):
    """All terms refined together by variable projection: the frequencies are the nonlinear unknowns
    (Levenberg-Marquardt on the residual left after the amplitudes and phases' linear least squares), which
    avoids the badly scaled joint problem of (b, c, d) and the flat direction of a constant (c = 0) term.
    Returns the parameters with every c >= 0, or None when the solver fails."""
    from scipy.optimize import least_squares
    sw = np.sqrt(w)
    c_all = np.asarray(theta[1::3], float).copy()
    free = np.arange(c_all.size) if free is None else np.asarray(free)

    def resid(cf):
        c = c_all.copy()
        c[free] = cf
        return _amplitudes(x, y, sw, c)[2]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = least_squares(resid, c_all[free], method="lm", max_nfev=max_nfev * (free.size + 1), x_scale=1.0)
        c = c_all.copy()
        c[free] = res.x
        c = np.abs(c)           # sin(-c x) = -sin(c x): the amplitudes are refitted for |c|
        if not np.all(np.isfinite(c)):
            return None
        b, d, _ = _amplitudes(x, y, sw, c)
        out = np.empty(theta.size)
        out[0::3], out[1::3], out[2::3] = b, c, d
        return out if np.all(np.isfinite(out)) else None
    except (ValueError, RuntimeError, np.linalg.LinAlgError, FloatingPointError):
        return None


def frequency_grid(x, max_cycles=40, n=200):
    """Initial frequencies for the sines: 0 (a constant) and 0.25 to `max_cycles` cycles over the data's range
    (c = 2 pi k / range), finer at the low end."""
    span = float(np.max(x) - np.min(x))
    if not span > 0:
        return np.array([0.0])
    k = np.unique(np.concatenate([np.arange(0.25, 8.0, 0.0625), np.geomspace(8.0, max_cycles, n // 4)]))
    return np.concatenate([[0.0], 2.0 * np.pi * k / span])


def fit_sines(x, y, w, terms=SINE_TERMS, max_samples=MAX_FIT_SAMPLES, max_nfev=6, rng=None):
    """Sums of 1..8 sines (4.9), each fitted from the one before: the new term's frequency is the one of the grid
    that removes most of the remaining residual (a weighted periodogram), then all terms are refined together (variable
    projection: Levenberg-Marquardt over the frequencies, amplitudes and phases by linear least squares).  A refinement that fails or does worse keeps the previous
    parameters, so the fit never raises and R^2 never falls with D on the fitting data.  Fitted on at most
    max_samples samples (drawn with the rng); returns a list of models."""
    x, y, w = (np.asarray(a, float) for a in (x, y, w))
    rng = rng if rng is not None else np.random.default_rng(0)
    if x.size > max_samples:
        sel = rng.choice(x.size, max_samples, replace=False)
        xs, ys, ws = x[sel], y[sel], w[sel]
    else:
        xs, ys, ws = x, y, w
    domain = [float(x.min()), float(x.max())]
    pg = _Periodogram(xs, ws, frequency_grid(xs))
    out = []
    theta = np.zeros(0)
    sse_prev = float(np.sum(ws * ys ** 2))
    for D in range(1, max(terms) + 1):
        r = ys - (_sines(xs, theta) if theta.size else 0.0)
        b, c, d = pg.best_term(r)
        cand = np.concatenate([theta, [b, c, d]])
        # Every frequency refined together up to JOINT_TERMS terms; beyond, the new one alone (each fit then
        # costs a few hundred evaluations at most, for every pair of V).
        ref = _refine(xs, ys, ws, cand, max_nfev, None if D <= JOINT_TERMS else [D - 1])
        best = cand
        sse = float(np.sum(ws * (ys - _sines(xs, cand)) ** 2))
        if ref is not None:
            sse_ref = float(np.sum(ws * (ys - _sines(xs, ref)) ** 2))
            if sse_ref <= sse:
                best, sse = ref, sse_ref
        if not sse <= sse_prev:     # no better than D - 1 terms: the new term contributes nothing
            best = np.concatenate([theta, [0.0, c, 0.0]])
            sse = sse_prev
        theta, sse_prev = best, sse
        if D in terms:
            out.append({"model": "sines", "degree": D, "domain": domain,
                        "params": {"b": [float(v) for v in theta[0::3]], "c": [float(v) for v in theta[1::3]],
                                   "d": [float(v) for v in theta[2::3]]}})
    return out


def fit_pair(x, y, w, sines=True, rng=None):
    """Every model of (4.8) and (4.9) for y(x) with weights w, each with its "r2" on (x, y, w).  Samples with a
    non-finite x or y are dropped.  An empty list when fewer than 10 samples or x or y is constant."""
    x, y, w = (np.asarray(a, float) for a in (x, y, w))
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(w) & (w > 0)
    x, y, w = x[ok], y[ok], w[ok]
    if x.size < 10 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return []
    models = [m for m in fit_polys(x, y, w) if m is not None]
    if sines:
        models += fit_sines(x, y, w, rng=rng)
    for m in models:
        m["r2"] = weighted_r2(y, evaluate(m, x), w)
    return models


def select(models, margin=0.02):
    """(chosen, best): best is the model of highest R^2; chosen the simplest (fewest parameters, a polynomial
    before sines) whose R^2 is within `margin` of it -- the thesis' preference for the simpler model when a
    complex one correlates only slightly better (4.5).  (None, None) without models."""
    ok = [m for m in models if np.isfinite(m.get("r2", np.nan))]
    if not ok:
        return None, None
    best = max(ok, key=lambda m: m["r2"])
    chosen = min((m for m in ok if m["r2"] >= best["r2"] - margin), key=complexity)
    return chosen, best
