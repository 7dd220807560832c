"""sand.dustpy without DustPy: the per-pair mapping of the recipe onto a DustPy mass grid, its
mass conservation, and the reduction to DustPy's own collision model (checked against a
loop-by-loop transcription of DustPy 1.0's Fortran, dust.f90 coagulation_parameters / s_coag /
pfrag, written here independently of sand.dustpy). Always run (numpy only)."""
import math
import types

import numpy as np
import pytest

import sand
import sand.dustpy as sd
from sand.recipe import Recipe


# --- a DustPy-like grid ------------------------------------------------------------------------

def dustpy_grid(mmin=1e-12, mmax=1e5, per_decade=7):
    """DustPy's default mass grid: 7 bins per decade from 1e-12 to 1e5 g (120 bins)."""
    n = int(round(math.log10(mmax / mmin) * per_decade)) + 1
    return np.logspace(math.log10(mmin), math.log10(mmax), n)


# --- DustPy's fragmentation, transcribed loop by loop (0-based) ------------------------------------

def dustpy_fragmentation_reference(m, K, Sigma, pf, crat=10.0, fexc=1.0, slope=-11.0 / 6.0):
    """Mass source of fragmentation of DustPy's s_coag for one cell (K: kernel (Nm, Nm), j <= i)."""
    nm = m.size
    a = math.log10(m[0] / m[-1]) / (1.0 - nm)
    p = math.floor(math.log10(crat) / a)
    mi_m_mim1 = m * (1 - 10 ** (-a))
    mip1_m_mi = m * (10 ** a - 1)
    phi = np.zeros((nm, nm))
    for i in range(nm):
        phi[i, : i + 1] = m[: i + 1] ** (2 + slope)
        phi[i, : i + 1] /= phi[i, : i + 1].sum()
    A = np.zeros((nm, nm))
    klf = np.zeros((nm, nm), int)
    krm = np.zeros((nm, nm), int)
    eps = np.zeros((nm, nm))
    for i in range(nm):
        for j in range(0, i - p):  # Fortran j = 1 .. i-p-1 (1-based)
            klf[j, i] = j
            mrm = m[i] - fexc * m[j]
            A[j, i] = (1 + fexc) * m[j]
            krm[j, i] = np.nonzero(mrm <= m)[0][0] - 1
            if mrm == m[i]:
                krm[j, i] = i - 1
                eps[j, i] = fexc * m[j] / mi_m_mim1[i]
            else:
                eps[j, i] = (m[krm[j, i] + 1] - mrm) / mip1_m_mi[krm[j, i]]
        for j in range(max(0, i - p), i + 1):
            klf[j, i] = i
            A[j, i] = m[i] + m[j]
    S = np.zeros(nm)
    As = np.zeros(nm)
    Rf = np.zeros((nm, nm))
    for i in range(nm):
        for j in range(i + 1):
            Rf[j, i] = K[j, i] * pf[j, i] * Sigma[j] / m[j] * Sigma[i] / m[i]
            As[klf[j, i]] += A[j, i] * Rf[j, i]
    for i in range(nm):
        for j in range(i, nm):
            S[i] += As[j] * phi[j, i] / m[i]
    for i in range(nm):
        for j in range(0, i - p):
            k = krm[j, i]
            if k == i - 1:
                S[k] += eps[j, i] * Rf[j, i]
                S[k + 1] -= eps[j, i] * Rf[j, i]
                S[j] -= Rf[j, i]
            else:
                S[k] += eps[j, i] * Rf[j, i]
                S[k + 1] += (1 - eps[j, i]) * Rf[j, i]
                S[i] -= Rf[j, i]
                S[j] -= Rf[j, i]
        for j in range(max(0, i - p), i + 1):
            S[i] -= Rf[j, i]
            S[j] -= Rf[j, i]
    return S * m


def dustpy_pfrag_reference(v, vfrag):
    return np.array([[0.0 if x == 0 else (1.5 * (vfrag / x) ** 2 + 1) * math.exp(-1.5 * (vfrag / x) ** 2)
                      for x in row] for row in v])


def toy_cell(m, seed=3):
    """A kernel, a surface density and velocities of one cell, random but DustPy-shaped."""
    rng = np.random.default_rng(seed)
    nm = m.size
    a = (3 * m / (4 * math.pi * 1.67)) ** (1 / 3)
    K = np.pi * (a[:, None] + a[None, :]) ** 2 * rng.uniform(0.5, 2.0, (nm, nm))
    K = np.triu(K) * (1 - 0.5 * np.eye(nm))
    Sigma = 1e-3 * (m / m[0]) ** (1 / 6) * rng.uniform(0.2, 1.0, nm)
    Sigma[m > 1e2] = 1e-30
    v = 10 ** rng.uniform(0, 3, (nm, nm))
    v = np.triu(v) + np.triu(v, 1).T
    return K, Sigma, v


# --- the reduction --------------------------------------------------------------------------------

@pytest.mark.parametrize("grid", [dict(mmin=1e-12, mmax=1e5, per_decade=7), dict(mmin=1e-10, mmax=1e3, per_decade=3)])
def test_dustpy_model_reproduces_dustpys_fragmentation_source(grid):
    m = dustpy_grid(**grid)
    K, Sigma, v = toy_cell(m)
    vfrag = 100.0
    model = sd.DustPyModel(v_frag=vfrag)
    V = np.stack([np.zeros_like(v), v, np.zeros_like(v)])  # cells 0 and 2 are DustPy's boundaries
    mp = model.build(m, np.ones((3, m.size)), V)
    pf = dustpy_pfrag_reference(v, vfrag)
    np.testing.assert_allclose(mp.p_frag_matrix()[1], pf, rtol=1e-13, atol=1e-300)
    assert not mp.p_frag[0].any() and not mp.p_frag[2].any()
    ref = dustpy_fragmentation_reference(m, K, Sigma, pf)
    J = mp.frag_jacobian(1, K * pf, Sigma)
    ours = J @ Sigma
    scale = np.abs(ref).max()
    assert scale > 0
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-10 * scale)
    # and the erosion regime is really exercised: pairs with mass ratio > 10 fragment
    assert (mp.self_def[1] < 1).any()


def test_dustpy_model_step_probability():
    m = dustpy_grid(per_decade=3)
    _, _, v = toy_cell(m)
    mp = sd.DustPyModel(v_frag=100.0, p_frag="step").build(m, 1.0, np.stack([v, v, v]))
    np.testing.assert_array_equal(mp.p_frag_matrix()[1], (v > 100.0).astype(float))
    with pytest.raises(ValueError, match="p_frag"):
        sd.DustPyModel(p_frag="linear")


def test_a_different_slope_changes_the_source():
    """The check can fail: DustPy's model with another fragment slope is not DustPy's default."""
    m = dustpy_grid(per_decade=3)
    K, Sigma, v = toy_cell(m)
    V = np.stack([v, v, v])
    pf = dustpy_pfrag_reference(v, 100.0)
    ref = dustpy_fragmentation_reference(m, K, Sigma, pf)
    mp = sd.DustPyModel(v_frag=100.0, slope=-1.5).build(m, 1.0, V)
    ours = mp.frag_jacobian(1, K * pf, Sigma) @ Sigma
    assert np.abs(ours - ref).max() > 1e-3 * np.abs(ref).max()


# --- the recipe's mapping -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def recipe():
    # the seed's rule and its three branches (data/recipe also holds the tables over the mass
    # ratio, which the default rule takes first: test_the_mass_ratio_branch_maps_as_the_global_one)
    return Recipe("quartz", branch="seed")


@pytest.fixture(scope="module")
def recipe_mapping(recipe):
    """The recipe on DustPy's default grid for three cells: fluffy, compact, DustPy's fill 1."""
    m = dustpy_grid()
    nm = m.size
    rng = np.random.default_rng(7)
    v = 10 ** rng.uniform(-1, 4, (nm, nm))  # 1 mm/s .. 100 m/s
    v = np.triu(v) + np.triu(v, 1).T
    V = np.stack([v, v, v, v, v])
    fill = np.array([0.12, 0.12, 0.2, 1.0, 1.0])[:, None] * np.ones(nm)
    mp = sd.RecipeModel(recipe).build(m, fill, V)
    return m, V, fill, mp


def test_recipe_mapping_conserves_mass_per_pair(recipe_mapping):
    m, V, fill, mp = recipe_mapping
    for r in (1, 2, 3):
        assert (mp.p_frag[r] > 0).sum() > 1000  # many fragmenting pairs, all branches below
        assert mp.mass_balance(r).max() < 1e-12
        F = mp.dense(r)
        assert F.min() > -1e-15
    branches = set(np.unique(mp.info["branch"][1:4]))
    assert branches == {0, 1, 2}


def test_the_mass_ratio_branch_maps_as_the_global_one():
    """The default recipe takes the shipped tables over the mass ratio (branch 3) first; its
    distribution is the global one's, so the mapping keeps every pair's mass there too, and the
    Jacobian's columns sum to zero."""
    rec = Recipe("quartz")
    m = dustpy_grid()
    nm = m.size
    rng = np.random.default_rng(11)
    v = 10 ** rng.uniform(0, 3.5, (nm, nm))  # 1 cm/s .. 30 m/s
    v = np.triu(v) + np.triu(v, 1).T
    V = np.stack([v, v, v])
    mp = sd.RecipeModel(rec).build(m, 0.15, V)
    br = mp.info["branch"][1]
    assert (br == 3).sum() > 1000, np.unique(br, return_counts=True)
    assert mp.mass_balance(1).max() < 1e-12
    assert mp.dense(1).min() > -1e-15
    a = (3 * m / (4 * math.pi * 2.65)) ** (1 / 3)
    K = np.triu(np.pi * (a[:, None] + a[None, :]) ** 2 * V[1])
    Sigma = np.full(nm, 1e-4)
    J = mp.frag_jacobian(1, K * mp.p_frag_matrix()[1], Sigma)
    loss = (K * mp.p_frag_matrix()[1] * (Sigma / m)[:, None]).sum(axis=0)
    ok = loss > 0
    assert ok.sum() > 50
    assert np.max(np.abs(J.sum(axis=0))[ok] / loss[ok]) < 1e-12
    # the mapped large fragments of a pair in that branch lie where the recipe puts them
    me = np.maximum(m, rec.m0)
    out = rec.evaluate(me[mp.ii], me[mp.jj], 0.15, 0.15, v[mp.jj, mp.ii])
    assert np.array_equal(out["branch"], br)


def test_recipe_jacobian_columns_conserve_mass(recipe_mapping):
    """Every column of the fragmentation Jacobian sums to zero: no mass made or lost, also for a
    monomer eroding a 1e5 g body (where 1 - (1 - eps) would lose all digits)."""
    m, V, fill, mp = recipe_mapping
    nm = m.size
    a = (3 * m / (4 * math.pi * 2.65)) ** (1 / 3)
    K = np.triu(np.pi * (a[:, None] + a[None, :]) ** 2 * V[2])
    Sigma = np.full(nm, 1e-4)
    J = mp.frag_jacobian(2, K * mp.p_frag_matrix()[2], Sigma)
    # scale per column: the loss rate of the larger partner, sum_j K n_j
    loss = (K * mp.p_frag_matrix()[2] * (Sigma / m)[:, None]).sum(axis=0)
    ok = loss > 0
    assert ok.sum() > 50
    assert np.max(np.abs(J.sum(axis=0))[ok] / loss[ok]) < 1e-12


def test_mapping_follows_the_recipe(recipe_mapping, recipe):
    """Velocity, filling factor and mass ratio change the mapped outcome as the recipe says."""
    m, V, fill, mp = recipe_mapping
    me = np.maximum(m, recipe.m0)
    for r in (1, 3):
        out = recipe.evaluate(me[mp.ii], me[mp.jj], fill[r, mp.ii], fill[r, mp.jj], V[r, mp.jj, mp.ii])
        # p_frag is the recipe's branch: 0 for hit-and-stick, 1 otherwise
        np.testing.assert_array_equal(mp.p_frag[r], (out["branch"] != 0).astype(float))
        # the power-law share is the recipe's ejected mass over the pair mass
        frag = out["branch"] != 0
        share = out["ejected_mass"] / (me[mp.ii] + me[mp.jj])
        np.testing.assert_allclose(mp.pl_w[r, frag, 0], np.clip(share[frag], 0, 1), rtol=1e-14, atol=1e-300)
        # the slope is the recipe's q (between the two nodes it is mixed from)
        glob = out["branch"] == 2
        qn = mp.q
        a, t = mp.pl_a[r, glob, 0].astype(int), mp.pl_t[r, glob, 0]
        np.testing.assert_allclose((1 - t) * qn[a] + t * qn[a + 1], out["q"][glob], atol=1e-12)
    # a filling factor changes the outcome (compact 1.0 -> clamped at 0.251; fluffy 0.12)
    assert not np.allclose(mp.pl_w[1], mp.pl_w[3])
    # hit-and-stick below 5 E_roll, fragmentation above, for two equal 1000-monomer aggregates
    N = 1000
    mass = N * recipe.m0
    k = int(np.argmin(np.abs(m - mass)))
    E_roll = recipe.E_roll
    v5 = math.sqrt(2 * 5 * E_roll / (m[k] / 2))
    vv = np.full((1, m.size, m.size), 0.9 * v5)
    vv2 = np.full((1, m.size, m.size), 1.1 * v5)
    lo = sd.RecipeModel(recipe).build(m, 0.15, np.concatenate([vv, vv, vv]))
    hi = sd.RecipeModel(recipe).build(m, 0.15, np.concatenate([vv2, vv2, vv2]))
    p = np.nonzero((mp.ii == k) & (mp.jj == k))[0][0]
    assert lo.p_frag[1, p] == 0 and hi.p_frag[1, p] == 1


def test_the_large_fragment_lies_where_the_recipe_puts_it(recipe):
    """Global branch: the mapped distribution's mass above M/4 has its mass-weighted mean at M_G
    (to the bin width) and the power law holds M_r/(1+M_r) of the mass."""
    m = dustpy_grid(per_decade=20, mmin=1e-11, mmax=1e-6)
    nm = m.size
    v = np.full((nm, nm), 600.0)
    mp = sd.RecipeModel(recipe).build(m, 0.155, np.stack([v, v, v]))
    me = np.maximum(m, recipe.m0)
    out = recipe.evaluate(me[mp.ii], me[mp.jj], 0.155, 0.155, 600.0)
    k = int(np.argmin(np.abs(m - 1000 * recipe.m0)))
    p = np.nonzero((mp.ii == k) & (mp.jj == k))[0][0]
    assert out["branch"][p] == 2
    F = mp.dense(1, [p])[0]
    M = 2 * m[k]
    big = F.copy()
    big[m < M / 4] = 0
    mean = (big * m).sum() / big.sum() / M
    step = 10 ** (1 / 20)
    assert abs(math.log(mean / out["M_G"][p])) < math.log(step)
    assert mp.pl_w[1, p, 0] == pytest.approx(out["M_r"][p] / (1 + out["M_r"][p]), rel=1e-12)


def test_bins_below_a_monomer_collide_as_monomers_and_receive_nothing(recipe_mapping, recipe):
    m, V, fill, mp = recipe_mapping
    k_lo = mp.info["k_lo"]
    assert mp.info["below_monomer_bins"] == int((m < recipe.m0).sum()) == 3
    assert m[k_lo - 1] < recipe.m0 <= sd.log_grid_edges(m)[k_lo + 1]
    F = mp.dense(1)
    assert np.abs(F[:, :k_lo]).max() == 0.0
    flags = mp.info["flags"]
    assert flags["below_monomer"][1][mp.jj < k_lo].all()
    assert not flags["below_monomer"][1][mp.jj >= k_lo].any()


def test_mapping_memory_at_120_bins_and_20_cells(recipe):
    m = dustpy_grid()
    nm = m.size
    v = np.full((20, nm, nm), 300.0)
    mp = sd.RecipeModel(recipe).build(m, 0.15, v)
    dense = 20 * nm * nm * nm * 8
    assert dense > 270e6  # what bin_masses would need
    assert mp.nbytes < 0.2 * dense


def test_mapping_rejects_bad_input(recipe):
    m = dustpy_grid(per_decade=2)
    v = np.full((3, m.size, m.size), 100.0)
    with pytest.raises(ValueError, match="v: expected shape"):
        sd.RecipeModel(recipe).build(m, 0.2, v[:, :-1])
    v[1, 2, 3] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        sd.RecipeModel(recipe).build(m, 0.2, v)
    with pytest.raises(ValueError, match="mass grid"):
        sd.log_grid_edges([1.0, 1.0])


# --- attach() on a stand-in, without DustPy ---------------------------------------------------------

def fake_sim(rhos=1.67):
    m = dustpy_grid(per_decade=2)
    ns = types.SimpleNamespace
    return ns(grid=ns(m=m), dust=ns(Sigma=np.ones((3, m.size)), rhos=np.full((3, m.size), rhos),
                                    fill=np.ones((3, m.size))), ini=ns())


def test_attach_refuses_a_monomer_density_other_than_the_materials():
    with pytest.raises(ValueError, match=r"rhoMonomer = 2.65"):
        sd.attach(fake_sim(1.67))


def test_attach_refuses_what_is_not_an_initialised_simulation():
    with pytest.raises(ValueError, match="dustpy.Simulation"):
        sd.attach(object())
    s = fake_sim(2.65)
    s.dust.Sigma = None
    with pytest.raises(ValueError, match="initialize"):
        sd.attach(s)


def test_attach_refuses_bad_fill():
    s = fake_sim(2.65)
    with pytest.raises(ValueError, match="fill"):
        sd.attach(s, fill=1.5)


def test_mass_ratio_selects_local_erosion_or_global_fragmentation(recipe):
    """At one velocity a partner 1/20 of the target is in the local branch (a remnant near the
    target's bin, ejecta below the projectile's), one of 1/5 in the global branch (a Gaussian
    large fragment): the mapping puts the mass where each branch says."""
    m = dustpy_grid(per_decade=10, mmin=1e-11, mmax=1e-6)
    nm = m.size
    v = np.full((nm, nm), 300.0)
    mp = sd.RecipeModel(recipe).build(m, 0.15, np.stack([v, v, v]))
    i = int(np.argmin(np.abs(m - 2000 * recipe.m0)))
    j_loc = i - 13  # mass ratio 10^-1.3 = 0.05
    j_glo = i - 7   # mass ratio 10^-0.7 = 0.2
    br = mp.info["branch"][1]
    p_loc = np.nonzero((mp.ii == i) & (mp.jj == j_loc))[0][0]
    p_glo = np.nonzero((mp.ii == i) & (mp.jj == j_glo))[0][0]
    assert br[p_loc] == 1 and br[p_glo] == 2
    F_loc, F_glo = mp.dense(1, [p_loc, p_glo])
    # local: the remnant M - m_ej sits in the two bins around it, the ejecta below M/4
    out = recipe.evaluate(m[i], m[j_loc], 0.15, 0.15, 300.0)
    M = m[i] + m[j_loc]
    ej = float(out["ejected_mass"])
    k = int(np.searchsorted(m, M - ej) - 1)
    assert F_loc[k] + F_loc[k + 1] == pytest.approx(1 - ej / M, rel=1e-12)
    assert F_loc[k] * m[k + 1] / (F_loc[k + 1] * m[k]) == pytest.approx((m[k + 1] - (M - ej)) / ((M - ej) - m[k]))
    top = int(np.searchsorted(sd.log_grid_edges(m), min(ej, M / 4), side="right") - 1)
    assert top < k and F_loc[top + 1:k].sum() == 0.0  # the ejecta end in the bin of min(m_ej, M/4)
    assert F_loc[: top + 1].sum() == pytest.approx(ej / M, rel=1e-12)
    # global: the large fragments spread below the pair mass around M_G M (a Gaussian, not two bins)
    out = recipe.evaluate(m[i], m[j_glo], 0.15, 0.15, 300.0)
    assert (F_glo > 1e-3).sum() > 3
    M = m[i] + m[j_glo]
    big = np.where(m > M / 4, F_glo, 0.0)
    assert abs(np.log10((big * m).sum() / big.sum() / (float(out["M_G"]) * M))) < 0.1


def test_force_q_gives_one_slope_for_every_pair(recipe):
    m = dustpy_grid(per_decade=3)
    nm = m.size
    v = np.full((3, nm, nm), 500.0)
    mp = sd.RecipeModel(recipe, force_q=1 / 6).build(m, 0.15, v)
    frag = mp.p_frag[1] > 0
    assert frag.sum() > 10
    q = (1 - mp.pl_t[1, frag, 0]) * mp.q[mp.pl_a[1, frag, 0]] + mp.pl_t[1, frag, 0] * mp.q[mp.pl_a[1, frag, 0] + 1]
    np.testing.assert_allclose(q, 1 / 6, atol=1e-14)
    assert mp.mass_balance(1).max() < 1e-12
