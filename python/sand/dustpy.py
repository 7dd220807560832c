"""sand.dustpy: DustPy (Stammler & Birnstiel 2022) on sand's collision recipe.

    import dustpy, sand.dustpy
    sim = dustpy.Simulation(); sim.ini.dust.rhoMonomer = 2.65; sim.initialize()
    coupling = sand.dustpy.attach(sim, fill=0.15)     # from now on sim.run() uses the recipe
    print(coupling.report())

DustPy decides every collision of mass bins j <= i at radius r by one fragmentation velocity:
a sticking probability p.stick, a fragmentation probability p.frag, and a fragment model that
does not depend on r (a power law n(m) ~ m^-11/6 up to the larger partner, or erosion above a
mass ratio of 10). The recipe's outcome depends on the pair *and* the cell (velocity, filling
factor), and its fragment slope q changes from pair to pair, so it cannot be written into
DustPy's r-independent arrays (A, eps, lf_ind, rm_ind, phi). attach() therefore

* sets p.frag per pair and cell from the recipe's branch (1 where the recipe says local or
  global, 0 for hit-and-stick; p.stick = 1 - p.frag as DustPy does), and keeps DustPy's own
  sticking machinery (Brauer et al. 2008, mass conserving to rounding) for the sticking part
  (the mass-ratio branch, where the shipped tables over the mass ratio cover the pair, fragments
  as the global branch does);
* replaces the fragmentation part of S.coag and of the implicit Jacobian with its own term
  built from a compact per-pair mapping of the recipe's fragment distribution onto DustPy's
  mass grid (class Mapping): a power law of slope q (discrete, as DustPy's: mass in bin l
  ~ m_l^q, DustPy's n(m) ~ m^gamma with gamma = q - 2), the Gaussian large-fragment component
  binned exactly by its error function, and the remnant (local branch) split between the two
  neighbouring bins so that mass and number are kept.

Everything is cgs. The module needs only numpy to build and check a mapping (the tests run
without DustPy); attach() needs an initialised dustpy.Simulation. See docs/dustpy.md.
"""
from __future__ import annotations

import math as _math
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as _np

from . import recipe as _recipe
from ._errors import Error

# the recipe's branch codes (sand.recipe.BRANCHES)
_HIT_AND_STICK, _LOCAL, _GLOBAL, _MASS_RATIO = (_recipe.BRANCHES.index(b)
                                                for b in ("hit-and-stick", "local", "global", "mass-ratio"))

__all__ = ["attach", "Coupling", "Mapping", "RecipeModel", "DustPyModel", "log_grid_edges", "q_nodes"]


# --- grid helpers ---------------------------------------------------------------------------

def log_grid_edges(m: Any) -> _np.ndarray:
    """Bin edges of a log mass grid: geometric midpoints, outer edges half a step out."""
    m = _np.asarray(m, dtype=float)
    if m.ndim != 1 or m.size < 2 or not _np.all(_np.isfinite(m)) or _np.any(m <= 0) or _np.any(_np.diff(m) <= 0):
        raise Error("m: the mass grid must be a 1-d, finite, positive, strictly increasing array of >= 2 bins")
    e = _np.empty(m.size + 1)
    e[1:-1] = _np.sqrt(m[:-1] * m[1:])
    e[0] = m[0] ** 2 / e[1]
    e[-1] = m[-1] ** 2 / e[-2]
    return e


def q_nodes(extra: Sequence[float] = ()) -> _np.ndarray:
    """The slopes q (F = dM/dln m ~ m^q) on which the power-law shapes are tabulated: -2 ... 1
    in steps of 0.025, plus DustPy's default 1/6 (gamma = -11/6) and any `extra` slopes, so
    that those are represented exactly. A pair's q is interpolated linearly between its two
    neighbouring nodes (the two shapes are mixed; each holds its mass exactly)."""
    base = _np.round(_np.arange(-80, 41) * 0.025, 12)
    return _np.unique(_np.concatenate([base, [1.0 / 6.0], _np.asarray(extra, float).ravel()]))


def _ndtr(x):
    """Standard normal CDF (scipy's if present; otherwise math.erf element-wise)."""
    try:
        from scipy.special import ndtr
        return ndtr(x)
    except ImportError:  # pragma: no cover - scipy is a DustPy dependency
        return 0.5 * (1.0 + _np.frompyfunc(_math.erf, 1, 1)(_np.asarray(x) / _math.sqrt(2.0)).astype(float))


def _pairs(nm):
    """Index arrays (j, i) of the pairs j <= i, DustPy's ordering of K[r, j, i]."""
    jj, ii = _np.triu_indices(nm)
    return jj, ii


# --- the compact mapping --------------------------------------------------------------------

class Mapping:
    """Fragmentation outcomes of every pair (j <= i) in every cell, on DustPy's mass grid.

    For cell r and pair p the fragments of one collision put the mass fraction F[k] of
    m_i + m_j into bin k (sum_k F[k] = 1). F is stored compactly:
      * up to two power-law components c: weight pl_w[r, p, c], slope node index pl_a and
        interpolation weight pl_t (q between q[a] and q[a+1]), top bin pl_K; the shape is
        mass in bin l ~ m_l^q for k_lo <= l <= K, normalised;
      * `top` entries: bin index top_k[r, p, e] and mass fraction top_f[r, p, e] (the binned
        Gaussian, the remnant split between two bins);
      * self_def[r, p]: the larger partner's bin i loses self_def particles per collision
        (1, unless the remnant stays next to m_i: then a remnant of m_i + Delta is split
        between bin i and its neighbour with number fraction self_def = |Delta| / (bin
        spacing) moved, computed from Delta itself, as DustPy does, so that no 1 - (1 - eps)
        cancels when a monomer erodes a 1e5 g body).
    p_frag[r, p] is the fraction of collisions that fragment (the rest sticks, DustPy's own
    sticking). Memory: 8 + 2 + 1 bytes per entry, Nr x Nm(Nm+1)/2 x (top entries + 2 x 4).
    """

    def __init__(self, m, k_lo, q, p_frag, pl_w, pl_a, pl_t, pl_K, top_k, top_f, self_def=None, info=None):
        self.m = _np.asarray(m, float)
        self.nm = self.m.size
        self.k_lo = int(k_lo)
        self.q = _np.asarray(q, float)
        self.jj, self.ii = _pairs(self.nm)
        self.p_frag = p_frag
        self.pl_w, self.pl_a, self.pl_t, self.pl_K = pl_w, pl_a, pl_t, pl_K
        self.top_k, self.top_f = top_k, top_f
        self.self_def = _np.ones(p_frag.shape) if self_def is None else self_def
        self.info = info or {}
        # shape tables: mq[a, l] = m_l^q_a on l >= k_lo, Z[a, K] = sum_{k_lo <= l <= K} mq[a, l]
        lm = _np.log(self.m)
        self.mq = _np.exp(self.q[:, None] * (lm - lm[self.k_lo])[None, :])  # scaled by m_klo^-q: same shapes
        self.mq[:, : self.k_lo] = 0.0
        self.Z = _np.cumsum(self.mq, axis=1)

    @property
    def nr(self) -> int:
        return self.p_frag.shape[0]

    @property
    def nbytes(self) -> int:
        """Bytes held by the per-pair arrays."""
        return sum(x.nbytes for x in (self.p_frag, self.pl_w, self.pl_a, self.pl_t, self.pl_K, self.top_k, self.top_f,
                                      self.self_def))

    def p_frag_matrix(self) -> _np.ndarray:
        """p.frag as DustPy's (Nr, Nm, Nm), symmetric."""
        P = _np.zeros((self.nr, self.nm, self.nm))
        P[:, self.jj, self.ii] = self.p_frag
        P[:, self.ii, self.jj] = self.p_frag
        return P

    def dense(self, r: int, pairs: Optional[Any] = None) -> _np.ndarray:
        """F[p, k] of cell r (rows: pairs, or the selected pair indices): the mass fraction of
        m_i + m_j put into bin k by one fragmenting collision. For tests and plots only
        (memory Npairs x Nm)."""
        sel = _np.arange(self.jj.size) if pairs is None else _np.asarray(pairs)
        F = _np.zeros((sel.size, self.nm))
        rows = _np.arange(sel.size)
        for c in range(self.pl_w.shape[2]):
            w, a, t, K = (x[r, sel, c] for x in (self.pl_w, self.pl_a, self.pl_t, self.pl_K))
            K = K.astype(int)
            for aa, tt in ((a, 1.0 - t), (_np.minimum(a + 1, self.q.size - 1), t)):
                shape = self.mq[aa] / self.Z[aa, K][:, None]
                shape[_np.arange(self.nm)[None, :] > K[:, None]] = 0.0
                F += (w * tt)[:, None] * shape
        k = self.top_k[r, sel].astype(int)
        _np.add.at(F, (_np.broadcast_to(rows[:, None], k.shape), k), self.top_f[r, sel])
        i, j = self.ii[sel], self.jj[sel]
        F[rows, i] += (1.0 - self.self_def[r, sel]) * self.m[i] / (self.m[i] + self.m[j])
        return F

    def frag_jacobian(self, r, Kf, Sigma, SigmaFloor=None):
        """The fragmentation part of the coagulation Jacobian of cell r, (Nm, Nm), in DustPy's
        form: S_frag = J @ Sigma with each pair attributed to the column of its larger partner i
        (J[k, i] = Kf[j, i] n_j (gain_k - loss_k) / m_i). Kf: (Nm, Nm) DustPy kernel times the
        fragmenting fraction (only j <= i used), Sigma: (Nm,) surface density [g/cm^2];
        SigmaFloor: as DustPy, only pairs up to the largest bin above the floor collide."""
        nm, m = self.nm, self.m
        jj, ii = self.jj, self.ii
        n = Sigma / m
        C = Kf[jj, ii] * n[jj]
        if SigmaFloor is not None:
            above = _np.nonzero(Sigma > SigmaFloor)[0]
            imax = above[-1] if above.size else -1  # DustPy: maxloc of an empty mask is 0, no pair
            C = _np.where(ii <= imax, C, 0.0)
        act = _np.nonzero(C > 0.0)[0]
        J = _np.zeros(nm * nm)
        if act.size == 0:
            return J.reshape(nm, nm)
        C = C[act]
        j, i = jj[act], ii[act]
        # losses: one particle of each partner per collision
        J += _np.bincount(i * nm + i, weights=-C * self.self_def[r, act], minlength=nm * nm)
        J += _np.bincount(j * nm + i, weights=-C * m[j] / m[i], minlength=nm * nm)
        coef = C * (m[i] + m[j]) / m[i]
        # top entries (Gaussian bins, remnant)
        tk = self.top_k[r, act].astype(_np.int64)
        J += _np.bincount((tk * nm + i[:, None]).ravel(), weights=(coef[:, None] * self.top_f[r, act]).ravel(),
                          minlength=nm * nm)
        J = J.reshape(nm, nm)
        # power laws: accumulate per (column i, slope node, top bin K), then spread
        a_all, K_all, v_all, i_all = [], [], [], []
        for c in range(self.pl_w.shape[2]):
            w = self.pl_w[r, act, c]
            on = w > 0
            if not _np.any(on):
                continue
            a = self.pl_a[r, act, c][on].astype(_np.int64)
            t = self.pl_t[r, act, c][on]
            K = self.pl_K[r, act, c][on].astype(_np.int64)
            cw = coef[on] * w[on]
            a1 = _np.minimum(a + 1, self.q.size - 1)
            a_all += [a, a1]
            K_all += [K, K]
            v_all += [cw * (1.0 - t) / self.Z[a, K], cw * t / self.Z[a1, K]]
            i_all += [i[on], i[on]]
        if a_all:
            a = _np.concatenate(a_all)
            used, a = _np.unique(a, return_inverse=True)
            na = used.size
            K = _np.concatenate(K_all)
            col = _np.concatenate(i_all)
            # A[K, a, i]: weight of shape (node a, top bin K) in column i; K first so that the
            # cumulative sum runs over whole contiguous rows
            A = _np.bincount((K * na + a) * nm + col, weights=_np.concatenate(v_all), minlength=nm * na * nm)
            A = A.reshape(nm, na, nm)
            R = _np.cumsum(A[::-1], axis=0)[::-1]  # R[l, a, i] = sum_{K >= l} A[K, a, i]
            J += _np.einsum("al,lai->li", self.mq[used], R)
        return J

    def mass_balance(self, r: int) -> _np.ndarray:
        """Per pair of cell r: |sum_k F[k] - 1| (the fragments hold the pair's mass); 0 for
        pairs that do not fragment there (they stick, DustPy's own machinery)."""
        err = _np.abs(self.dense(r).sum(axis=1) - 1.0)
        return _np.where(self.p_frag[r] > 0, err, 0.0)


def _power_law_slot(qn, q):
    """Node index a and weight t with q = (1 - t) q[a] + t q[a+1] (clamped to the node range)."""
    q = _np.clip(q, qn[0], qn[-1])
    a = _np.clip(_np.searchsorted(qn, q, side="right") - 1, 0, qn.size - 2)
    t = (q - qn[a]) / (qn[a + 1] - qn[a])
    exact = q == qn[-1]
    t = _np.where(exact, 1.0, t)
    return a.astype(_np.int16), t


def _bin_of(edges, x, nm):
    """Index of the bin holding mass x (clamped to the grid)."""
    return _np.clip(_np.searchsorted(edges, x, side="right") - 1, 0, nm - 1)


def _split_near(m, i, delta, M):
    """A single fragment of mass m_i + delta next to bin i (|delta| below the bin spacing): the
    number fraction e = |delta| / (m_i - m_i-1) (delta < 0) or delta / (m_i+1 - m_i) goes to the
    neighbouring bin, the rest stays in bin i. Returns (near, neighbour bin, its mass fraction
    of M, e); near is False where the fragment is not next to bin i (use _split)."""
    nm = m.size
    down = delta <= 0
    lo = _np.maximum(i - 1, 0)
    up = _np.minimum(i + 1, nm - 1)
    gap = _np.where(down, m[i] - m[lo], m[up] - m[i])
    with _np.errstate(divide="ignore", invalid="ignore"):
        e = _np.abs(delta) / gap
    near = (gap > 0) & (e <= 1.0) & _np.where(down, i > 0, i < nm - 1)
    k = _np.where(down, lo, up)
    e = _np.where(near, e, 0.0)
    return near, k, e * m[k] / M, e


def _split(m, x, k_lo):
    """The two-bin split of a single fragment of mass x (DustPy's remnant rule): bins k, k+1
    with m_k <= x < m_k+1 and number fractions eps, 1 - eps (eps m_k + (1-eps) m_k+1 = x); as
    mass fractions of x: eps m_k / x, (1 - eps) m_k+1 / x. Outside [m_klo, m_-1] all into the
    end bin."""
    nm = m.size
    k = _np.clip(_np.searchsorted(m, x, side="right") - 1, k_lo, nm - 2)
    eps = (m[k + 1] - x) / (m[k + 1] - m[k])
    lo = x <= m[k_lo]
    hi = x >= m[-1]
    f_lo = _np.where(lo, 1.0, _np.where(hi, 0.0, eps * m[k] / x))
    f_hi = _np.where(lo, 0.0, _np.where(hi, 1.0, 1.0 - f_lo))
    k = _np.where(hi, nm - 2, k)
    return k, f_lo, f_hi


# --- outcome models ---------------------------------------------------------------------------

class RecipeModel:
    """The recipe as DustPy's fragmentation model.

    recipe: a sand.recipe.Recipe; window_decades: the Gaussian component is binned exactly in
    the bins within this many decades below m_i + m_j, its (small) tail below that goes to a
    q = 1 power law (flat dM/dm, the Gaussian's shape far below its mean)."""

    def __init__(self, recipe: _recipe.Recipe, window_decades: float = 2.0, force_q: Optional[float] = None) -> None:
        self.recipe = recipe
        self.m0 = recipe.m0
        self.window_decades = float(window_decades)
        # force_q: one slope for every pair instead of the recipe's (what DustPy's own arrays
        # could hold; used to measure what the per-pair slope changes)
        self.force_q = None if force_q is None else float(force_q)

    def build(self, m: Any, fill: Any, v: Any, mask_cells: Optional[Any] = None) -> "Mapping":
        """Mapping for grid m (Nm,), fill (Nr, Nm), relative velocity v (Nr, Nm, Nm) [cm/s]."""
        m = _np.asarray(m, float)
        nm = m.size
        fill = _np.asarray(fill, float)
        v = _np.asarray(v, float)
        nr = v.shape[0]
        if v.shape != (nr, nm, nm):
            raise Error(f"v: expected shape (Nr, {nm}, {nm}), got {v.shape}")
        fill = _np.broadcast_to(fill, (nr, nm))
        # DustPy collides nothing in its two boundary cells (and leaves NaN velocities there)
        v = v.copy()
        v[0] = 0.0
        v[-1] = 0.0
        bad = ~_np.isfinite(v)
        if _np.any(bad):
            r, j, i = _np.argwhere(bad)[0]
            raise Error(f"v: relative velocity of bins {j}, {i} in cell {r} is {v[r, j, i]} (not finite)")
        edges = log_grid_edges(m)
        m0 = self.m0
        k_lo = int(_np.clip(_np.searchsorted(edges, m0, side="right") - 1, 0, nm - 1))
        qn = q_nodes([1.0] if self.force_q is None else [1.0, self.force_q])
        jj, ii = _pairs(nm)
        P = jj.size
        me = _np.maximum(m, m0)  # bins below one monomer collide as monomers
        mi, mj = me[ii][None, :], me[jj][None, :]
        vp = v[:, jj, ii]
        out = self.recipe.evaluate(mi, mj, fill[:, ii], fill[:, jj], vp)
        flags = self.recipe.validity(m[ii][None, :], m[jj][None, :], fill[:, ii], fill[:, jj], vp,
                                     below_monomer="monomer")
        br = out["branch"]
        M = _np.broadcast_to(mi + mj, (nr, P))
        p_frag = (br != 0).astype(float)
        p_frag[0] = 0.0
        p_frag[-1] = 0.0  # DustPy does not collide in its boundary cells
        if mask_cells is not None:
            p_frag[~_np.asarray(mask_cells)] = 0.0
        bpd = 1.0 / _np.log10(m[1] / m[0])
        W = max(1, int(_math.ceil(self.window_decades * bpd)))
        pl_w = _np.zeros((nr, P, 2))
        pl_a = _np.zeros((nr, P, 2), _np.int16)
        pl_t = _np.zeros((nr, P, 2))
        pl_K = _np.zeros((nr, P, 2), _np.int16)
        top_k = _np.zeros((nr, P, W + 2), _np.int16)
        top_f = _np.zeros((nr, P, W + 2))

        # the mass-ratio branch (3) builds its distribution as the global one does (docs/recipe.md)
        glob = (br == _GLOBAL) | (br == _MASS_RATIO)
        loc = br == _LOCAL
        # power law (global: M_r/(1+M_r) of M up to M/4; local: the ejecta up to min(m_ej, M/4))
        ej = out["ejected_mass"]
        f_pl = _np.where(glob | loc, ej / M, 0.0)
        f_pl = _np.clip(f_pl, 0.0, 1.0)
        hi = _np.where(glob, _np.maximum(m0, 0.25 * M),
                       _np.clip(_np.minimum(ej, 0.25 * M), m0, _np.maximum(m0, 0.25 * M)))
        a, t = _power_law_slot(qn, out["q"] if self.force_q is None else _np.full_like(M, self.force_q))
        pl_w[..., 0] = f_pl
        pl_a[..., 0] = a
        pl_t[..., 0] = t
        pl_K[..., 0] = _np.maximum(_bin_of(edges, hi, nm), k_lo)
        rest = 1.0 - f_pl  # Gaussian (global) or remnant (local)

        # local: the remnant M - m_ej, split between its two bins (mass and number kept); next
        # to the target's own bin from Delta = m_j - m_ej, free of the 1 - (1 - eps) cancellation
        self_def = _np.ones((nr, P))
        x = _np.maximum(M - ej, m0)
        k, f1, f2 = _split(m, x, k_lo)
        top_k[..., W] = _np.where(loc, k, 0)
        top_f[..., W] = _np.where(loc, rest * f1, 0.0)
        top_k[..., W + 1] = _np.where(loc, k + 1, 0)
        top_f[..., W + 1] = _np.where(loc, rest * f2, 0.0)
        # in the pair's own masses (a bin below a monomer collided as one: scale by M_true / M)
        M_true = (m[ii] + m[jj])[None, :]
        near, kn, fn, e = _split_near(m, _np.broadcast_to(ii, (nr, P)), m[jj][None, :] - ej * (M_true / M), M_true)
        near &= loc & (M - ej > m0)
        top_k[..., W] = _np.where(near, kn, top_k[..., W])
        top_f[..., W] = _np.where(near, fn, top_f[..., W])
        top_f[..., W + 1] = _np.where(near, 0.0, top_f[..., W + 1])
        self_def = _np.where(near, e, self_def)

        # global: Gaussian in dM/dm, mean M_G M, width sigma_G M, truncated to [m0, M]
        mu = out["M_G"] * M
        sg = out["sigma_G"] * M
        delta = glob & (sg <= 0)
        gauss = glob & ~delta
        # a zero-width Gaussian is one fragment: split like the remnant
        xd = _np.clip(mu, m0, M)
        k, f1, f2 = _split(m, xd, k_lo)
        top_k[..., W] = _np.where(delta, k, top_k[..., W])
        top_f[..., W] = _np.where(delta, rest * f1, top_f[..., W])
        top_k[..., W + 1] = _np.where(delta, k + 1, top_k[..., W + 1])
        top_f[..., W + 1] = _np.where(delta, rest * f2, top_f[..., W + 1])
        if _np.any(gauss):
            sgs = _np.where(gauss, sg, 1.0)
            c_lo = _ndtr((m0 - mu) / sgs)
            c_hi = _ndtr((M - mu) / sgs)
            span = c_hi - c_lo
            far = ~(span > 0)
            span = _np.where(far, 1.0, span)
            cdf = lambda y: _np.clip((_ndtr((y - mu) / sgs) - c_lo) / span, 0.0, 1.0)
            T = _np.maximum(_bin_of(edges, M, nm), k_lo)
            upper = _np.ones_like(M)  # cdf at the upper edge of the current bin (bin T: all above e_T)
            for w in range(W):
                kb = T - w
                valid = kb >= k_lo
                lower = _np.where(valid & (kb > k_lo), cdf(edges[_np.maximum(kb, 0)]), 0.0)
                frac = _np.where(valid, upper - lower, 0.0)
                top_k[..., w] = _np.where(gauss & valid, kb, 0)
                top_f[..., w] = _np.where(gauss, rest * frac, 0.0)
                upper = _np.where(valid, lower, upper)
            # what lies below the window: the Gaussian's low tail, as a q = 1 power law
            kb = T - W + 1
            tail = _np.where(gauss & (kb > k_lo), upper, 0.0)
            a1, t1 = _power_law_slot(qn, _np.ones_like(M))
            pl_w[..., 1] = rest * tail
            pl_a[..., 1] = a1
            pl_t[..., 1] = t1
            pl_K[..., 1] = _np.maximum(kb - 1, k_lo)
            if _np.any(far & gauss):  # the whole Gaussian outside [m0, M]: one fragment at the clamped mean
                fk = far & gauss
                top_f[..., :W] = _np.where(fk[..., None], 0.0, top_f[..., :W])
                pl_w[..., 1] = _np.where(fk, 0.0, pl_w[..., 1])
                top_k[..., W] = _np.where(fk, k, top_k[..., W])
                top_f[..., W] = _np.where(fk, rest * f1, top_f[..., W])
                top_k[..., W + 1] = _np.where(fk, k + 1, top_k[..., W + 1])
                top_f[..., W + 1] = _np.where(fk, rest * f2, top_f[..., W + 1])
        info = {"branch": br, "flags": flags, "k_lo": k_lo, "m0": m0, "window_bins": W,
                "below_monomer_bins": int(_np.sum(m < m0))}
        return Mapping(m, k_lo, qn, p_frag, pl_w, pl_a, pl_t, pl_K, top_k, top_f, self_def, info)


class DustPyModel:
    """DustPy's own collision model, as a stand-in recipe: the plumbing check.

    v_frag [cm/s]; p_frag 'dustpy' (DustPy 1.0's smooth p_f = (1 + 3/2 x) exp(-3/2 x), x =
    (v_frag / v)^2) or 'step' (1 above v_frag); fragments with n(m) ~ m^slope (slope -11/6,
    i.e. q = slope + 2) up to the larger partner, or, above the mass ratio erosion_mass_ratio,
    erosion: excavated_mass x m_j plus the projectile into n(m) ~ m^slope up to m_j, and the
    remnant m_i - excavated_mass m_j split between two bins (DustPy's coagulation_parameters).
    """

    def __init__(self, v_frag: Any = 100.0, slope: float = -11.0 / 6.0, erosion_mass_ratio: float = 10.0,
                 excavated_mass: float = 1.0, p_frag: str = "dustpy") -> None:
        if p_frag not in ("dustpy", "step"):
            raise Error(f"p_frag must be 'dustpy' or 'step', got {p_frag!r}")
        self.v_frag = v_frag
        self.slope = float(slope)
        self.erosion_mass_ratio = float(erosion_mass_ratio)
        self.excavated_mass = float(excavated_mass)
        self.p_frag_kind = p_frag

    def p_frag(self, v, v_frag):
        if self.p_frag_kind == "step":
            return (v > v_frag).astype(float)
        with _np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            x = (v_frag / v) ** 2
            pf = (1.5 * x + 1.0) * _np.exp(-1.5 * x)
        return _np.where(v == 0.0, 0.0, pf)

    def build(self, m: Any, fill: Any, v: Any, mask_cells: Optional[Any] = None) -> "Mapping":
        m = _np.asarray(m, float)
        nm = m.size
        v = _np.asarray(v, float)
        nr = v.shape[0]
        jj, ii = _pairs(nm)
        P = jj.size
        vf = _np.broadcast_to(_np.asarray(self.v_frag, float).reshape(-1, 1) if _np.ndim(self.v_frag) else self.v_frag,
                              (nr, 1))
        p_frag = self.p_frag(v[:, jj, ii], vf)
        p_frag[0] = 0.0
        p_frag[-1] = 0.0
        q = self.slope + 2.0
        qn = q_nodes([q])
        a, t = _power_law_slot(qn, _np.full(P, q))
        # DustPy's grid constants (coagulation_parameters): p = floor(log10(ratio) / a_grid)
        agrid = _np.log10(m[0] / m[-1]) / (1.0 - nm)
        p = int(_np.floor(_np.log10(self.erosion_mass_ratio) / agrid))
        eros = jj < ii - p  # Fortran j <= i-p-1 with 1-based indices, the same in 0-based
        M = m[ii] + m[jj]
        fx = self.excavated_mass
        pl_w = _np.zeros((nr, P, 2))
        pl_a = _np.zeros((nr, P, 2), _np.int16)
        pl_t = _np.zeros((nr, P, 2))
        pl_K = _np.zeros((nr, P, 2), _np.int16)
        top_k = _np.zeros((nr, P, 2), _np.int16)
        top_f = _np.zeros((nr, P, 2))
        pl_w[..., 0] = _np.where(eros, (1.0 + fx) * m[jj] / M, 1.0)
        pl_a[..., 0] = a
        pl_t[..., 0] = t
        pl_K[..., 0] = _np.where(eros, jj, ii)
        # remnant of erosion: DustPy's krm / epsFrag (number fractions) as mass fractions of M
        mrm = m[ii] - fx * m[jj]
        krm = _np.argmax(mrm[:, None] <= m[None, :], axis=1) - 1
        same = mrm == m[ii]
        krm = _np.where(same, ii - 1, krm)
        mi_m_mim1 = m * (1.0 - 10.0 ** (-agrid))
        mip1_m_mi = m * (10.0 ** agrid - 1.0)
        kk = _np.clip(krm, 0, nm - 2)
        eps = _np.where(same, fx * m[jj] / mi_m_mim1[ii], (m[kk + 1] - mrm) / mip1_m_mi[kk])
        top_k[..., 0] = _np.where(eros, kk, 0)
        top_f[..., 0] = _np.where(eros, eps * m[kk] / M, 0.0)
        # remnant between bins i-1 and i: DustPy moves eps of particle i down (no 1 - (1 - eps))
        next_to_i = eros & (kk + 1 == ii)
        top_k[..., 1] = _np.where(eros & ~next_to_i, kk + 1, 0)
        top_f[..., 1] = _np.where(eros & ~next_to_i, (1.0 - eps) * m[kk + 1] / M, 0.0)
        self_def = _np.broadcast_to(_np.where(next_to_i, eps, 1.0), (nr, P)).copy()
        if mask_cells is not None:
            p_frag[~_np.asarray(mask_cells)] = 0.0
        return Mapping(m, 0, qn, p_frag, pl_w, pl_a, pl_t, pl_K, top_k, top_f, self_def,
                       {"k_lo": 0, "erosion_bins": p, "below_monomer_bins": 0})


# --- DustPy coupling --------------------------------------------------------------------------

class Coupling:
    """What attach() installed into a dustpy.Simulation: the model, the current mapping (rebuilt
    when the velocities or filling factors change by more than refresh_rtol), and the
    replaced updaters. detach() restores DustPy's own."""

    def __init__(self, sim: Any, model: Any, refresh_rtol: float = 1e-3) -> None:
        self.sim = sim
        self.model = model
        self.refresh_rtol = float(refresh_rtol)
        self.mapping = None
        self.builds = 0
        self._key = None
        self._saved = None
        self._cache = None

    # inputs and refresh
    def _inputs(self):
        sim = self.sim
        return _np.asarray(sim.grid.m, float), _np.array(sim.dust.fill, float), _np.array(sim.dust.v.rel.tot, float)

    def refresh(self, force: bool = False) -> "Mapping":
        """Rebuild the mapping if v.rel.tot or fill moved by more than refresh_rtol since the
        last build (always when force)."""
        m, fill, v = self._inputs()
        if not force and self._key is not None:
            v0, f0 = self._key
            # interior cells only: DustPy leaves NaN velocities in its boundary cells
            a, b = v[1:-1], v0[1:-1]
            dv = _np.max(_np.abs(a - b) / _np.maximum(_np.abs(b), 1e-300)) if a.size else 0.0
            df = _np.max(_np.abs(fill[1:-1] - f0[1:-1]) / f0[1:-1]) if a.size else 0.0
            if dv <= self.refresh_rtol and df <= self.refresh_rtol:
                return self.mapping
        self.mapping = self.model.build(m, fill, v)
        self._key = (v, fill)
        self.builds += 1
        return self.mapping

    # the replaced DustPy functions
    def p_frag(self, sim):
        return self.refresh().p_frag_matrix()

    def _frag_blocks(self, Sigma):
        """The per-cell fragmentation Jacobians for this Sigma; the last ones are kept, since
        the S.coag of one step's end and the Jacobian of the next step's start see the same
        Sigma and kernel."""
        sim = self.sim
        mp = self.refresh()
        Kf = _np.asarray(sim.dust.kernel) * _np.asarray(sim.dust.p.frag)
        Sig = _np.array(Sigma)
        floor = _np.asarray(sim.dust.SigmaFloor)
        c = self._cache
        if c is not None and c[0] is mp and _np.array_equal(c[1], Sig) and _np.array_equal(c[2], Kf) \
                and _np.array_equal(c[3], floor):
            return c[4]
        blocks = [(r, mp.frag_jacobian(r, Kf[r], Sig[r], floor[r])) for r in range(1, mp.nr - 1)]
        self._cache = (mp, Sig, Kf, floor.copy(), blocks)
        return blocks

    def S_coag(self, sim, Sigma=None):
        """DustPy's sticking (its own Fortran, with no fragmentation kernel) + sand's fragments."""
        from dustpy.std import dust_f
        if Sigma is None:
            Sigma = sim.dust.Sigma
        c = sim.dust.coagulation
        K = _np.asarray(sim.dust.kernel)
        S = dust_f.s_coag(c.stick, c.stick_ind, c.A, c.eps, c.lf_ind, c.rm_ind, c.phi, _np.zeros_like(K),
                          K * _np.asarray(sim.dust.p.stick), sim.grid.m, Sigma, sim.dust.SigmaFloor)
        Sig = _np.asarray(Sigma)
        for r, J in self._frag_blocks(Sigma):
            S[r] += J @ Sig[r]
        return S

    def jacobian(self, sim, x, dx=None, *args, **kwargs):
        """DustPy's Jacobian without its fragmentation (sticking, transport, boundaries) +
        sand's fragmentation blocks, one per cell."""
        import scipy.sparse as sp
        from dustpy.std import dust as std_dust
        pf = _np.array(sim.dust.p.frag)
        sim.dust.p.frag[...] = 0.0  # DustPy's generator then adds sticking only
        try:
            J = std_dust.jacobian(sim, x, dx, *args, **kwargs)
        finally:
            sim.dust.p.frag[...] = pf
        nm = int(sim.grid.Nm)
        rows, cols, vals = [], [], []
        for r, B in self._frag_blocks(sim.dust.Sigma):
            k, i = _np.nonzero(B)
            rows.append(r * nm + k)
            cols.append(r * nm + i)
            vals.append(B[k, i])
        if rows:
            Jf = sp.csc_matrix((_np.concatenate(vals), (_np.concatenate(rows), _np.concatenate(cols))), shape=J.shape)
            J = J + Jf
        return J

    def install(self) -> None:
        sim = self.sim
        self._saved = (sim.dust.p.frag.updater, sim.dust.S.coag.updater, sim.dust.Sigma.jacobinator)
        sim.dust.p.frag.updater = self.p_frag
        sim.dust.S.coag.updater = self.S_coag
        sim.dust.Sigma.jacobinator = self.jacobian
        sim.update()

    def detach(self) -> None:
        """Give the simulation back DustPy's own p.frag, S.coag and Jacobian."""
        if self._saved is None:
            return
        from dustpy import std
        sim = self.sim
        sim.dust.p.frag.updater = std.dust.p_frag
        sim.dust.S.coag.updater = std.dust.S_coag
        sim.dust.Sigma.jacobinator = std.dust.jacobian
        self._saved = None
        sim.update()

    def report(self) -> str:
        """What the mapping does with this grid: bins below one monomer, branches, and the
        share of collisions (weighted by their rate K n_i n_j) outside the tables per axis."""
        mp = self.refresh()
        info = mp.info
        sim = self.sim
        lines = [f"sand.dustpy: {type(self.model).__name__}, {mp.nr} cells x {mp.nm} bins, "
                 f"mapping {mp.nbytes / 2**20:.1f} MiB, built {self.builds} time(s)"]
        if "m0" in info:
            nb = info["below_monomer_bins"]
            lines.append(f"monomer mass {info['m0']:.4g} g: {nb} bin(s) below it (m < m0, from {mp.m[0]:.3g} g) "
                         f"collide as monomers; fragments go to bins >= {info['k_lo']} (m = {mp.m[info['k_lo']]:.3g} g)")
        if "flags" in info:
            K = _np.asarray(sim.dust.kernel)
            n = _np.asarray(sim.dust.Sigma) / mp.m
            rate = K[:, mp.jj, mp.ii] * n[:, mp.jj] * n[:, mp.ii]
            br = info["branch"]
            tot = rate.sum()
            if tot > 0:
                lines.append("collisions by rate: " + ", ".join(
                    f"{name} {100 * rate[br == b].sum() / tot:.1f} %" for b, name in enumerate(_recipe.BRANCHES)))
                lines.append("outside the tables (share of the collision rate), per axis:")
                lines.append(self.model.recipe.validity_summary(info["flags"], rate))
        return "\n".join(lines)


def attach(sim: Any, tables: Optional[str] = None, material: Any = "quartz", monomer_radius: Optional[Any] = None,
           fill: Optional[Any] = None, model: Optional[Any] = None, refresh_rtol: float = 1e-3,
           window_decades: float = 2.0) -> Coupling:
    """Make an initialised dustpy.Simulation run on sand's collision recipe.

    From then on every collision of mass bins j <= i at every radius uses the recipe with
    DustPy's relative velocity (sim.dust.v.rel.tot), masses (sim.grid.m) and filling factors
    (sim.dust.fill): p.frag is 1 where the recipe fragments or erodes (local or global
    branch) and 0 for hit-and-stick, sticking stays DustPy's, and the fragments follow the
    recipe (slope q, power-law share M_r, large-fragment mass M_G and width sigma_G, local
    remnant) through sand's own fragmentation source and Jacobian (see the module docstring).

    tables: None / 'seed' (the seed's tables), 'sand-n1000' (sand's own N = 1000 tables) or a
    table folder; material: 'quartz', 'ice', a .toml file or a sand.Material; monomer_radius
    [cm]: default the material's; fill: None (keep sim.dust.fill), a number, or a function of
    the mass grid returning (Nm,) or (Nr, Nm) filling factors (then sim.update() is called so
    that sizes, Stokes numbers and velocities follow); model: an outcome model with build()
    (default RecipeModel; DustPyModel gives DustPy's own model back, the plumbing check);
    refresh_rtol: rebuild the mapping when v.rel.tot or fill moved by more than this.

    DustPy's monomer density sim.dust.rhos must equal the material's density (quartz 2.65
    g/cm^3; DustPy's default rhoMonomer is 1.67): set sim.ini.dust.rhoMonomer before
    sim.initialize(). Masses below one monomer (DustPy's grid starts at 1e-12 g, a quartz
    monomer is 2.4e-12 g) collide as monomers and no fragment goes below the monomer's bin;
    Coupling.report() says how many bins that is. Returns the Coupling.
    """
    for name in ("grid", "dust", "ini"):
        if not hasattr(sim, name):
            raise Error("sim: expected a dustpy.Simulation")
    if getattr(sim.grid, "m", None) is None or getattr(sim.dust, "Sigma", None) is None:
        raise Error("sim: the simulation is not initialised (call sim.initialize() first)")
    if model is None:
        rec = _recipe.Recipe(material, tables=tables, monomer_radius=monomer_radius)
        rho = _np.asarray(sim.dust.rhos, float)
        from ._sand import Material
        mat = Material.resolve(material) if isinstance(material, str) else material
        if _np.any(_np.abs(rho - mat.density) > 1e-9 * mat.density):
            raise Error(f"sim.dust.rhos = {rho.min():g}..{rho.max():g} g/cm^3 differs from the density of "
                             f"{mat.name} ({mat.density:g} g/cm^3): set sim.ini.dust.rhoMonomer = {mat.density:g} "
                             f"before sim.initialize()")
        model = RecipeModel(rec, window_decades=window_decades)
    if fill is not None:
        m = _np.asarray(sim.grid.m, float)
        f = fill(m) if callable(fill) else fill
        f = _np.broadcast_to(_np.asarray(f, float), sim.dust.fill.shape)
        if not _np.all(_np.isfinite(f)) or _np.any(f <= 0) or _np.any(f > 1):
            raise Error("fill: filling factors must be in (0, 1]")
        sim.dust.fill[...] = f
    c = Coupling(sim, model, refresh_rtol=refresh_rtol)
    c.install()
    return c
