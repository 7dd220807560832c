"""What a DustPy user hit in sand.recipe (issue 24), each with its answer: tables by name, a
validity report per axis with a size flag, masses below one monomer, DustPy-shaped (Nr, n, n)
velocities, and many collisions sampled in one call."""
import os

import numpy as np
import pytest

from sand.recipe import Recipe, table_dir, log_grid_edges


@pytest.fixture(scope="module")
def r():
    return Recipe()


def test_tables_by_name():
    seed = Recipe(tables="seed", branch="seed")  # data/recipe holds mass-ratio/ too: the seed's rule
    own = Recipe(tables="sand-n1000")
    assert os.path.basename(own.tables_dir) == "sand-n1000"
    assert os.path.isfile(os.path.join(seed.tables_dir, "global_q.csv"))
    a = seed.evaluate(1000 * seed.m0, 1000 * seed.m0, 0.155, 0.155, 400.0)
    b = own.evaluate(1000 * own.m0, 1000 * own.m0, 0.155, 0.155, 400.0)
    assert a["branch"] == b["branch"] == 2
    assert a["q"] != b["q"]  # really other tables
    assert table_dir(own.tables_dir) == own.tables_dir  # a folder works too
    with pytest.raises(ValueError, match="neither a shipped set"):
        Recipe(tables="sand-n9999")
    # The tables with the paper's classes: another set, from 200-monomer pairs.
    classes = Recipe(tables="sand-classes")
    assert os.path.basename(classes.tables_dir) == "sand-classes"
    assert classes.size_monomers == 200
    c = classes.evaluate(200 * classes.m0, 200 * classes.m0, 0.155, 0.155, 400.0)
    assert c["branch"] == 2 and c["q"] != a["q"] and c["q"] != b["q"]


def test_validity_flags_size_extrapolation(r):
    """A 1 kg pair is inside the N = 1000 tables' rectangle (compiled in_domain True) but far
    outside their size: validity() says so."""
    out = r.evaluate(1e3, 1e3, 0.155, 0.155, 300.0)
    f = r.validity(1e3, 1e3, 0.155, 0.155, 300.0)
    assert out["in_domain"].all()
    assert f["size"].all() and f["any"].all()
    g = r.validity(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 300.0)
    assert not g["size"].any() and not g["any"].any()


def test_validity_says_which_axis_in_the_seed_branches():
    """DustPy's default fill of 1 is clamped to the seed's 0.251: flagged as phi_high."""
    seed = Recipe(branch="seed")
    m = 1000 * seed.m0
    f = seed.validity(m, m, 1.0, 1.0, 300.0)
    assert f["branch"][()] == 2 and f["phi_high"].all() and not f["in_domain"].any()
    f = seed.validity(m, m, 0.155, 0.155, 5e4)
    assert f["branch"][()] == 2 and f["energy_high"].all() and not f["phi_high"].any()
    f = seed.validity(1e-3 * m, m, 0.155, 0.155, 2000.0)  # a monomer at 20 m/s: local, above its 8 m/s
    assert f["branch"][()] == 1 and f["energy_high"].all() and not f["energy_low"].any()


def test_validity_says_which_axis(r):
    """The default recipe's mass-ratio branch: fill 1 lies above its tables' phi_ini (0.12-0.23)."""
    m = 1000 * r.m0
    f = r.validity(m, m, 1.0, 1.0, 300.0)
    assert f["branch"][()] == 3
    assert f["phi_high"].all() and not f["phi_low"].any() and not f["in_domain"].any()
    f = r.validity(m, m, 0.155, 0.155, 300.0)
    assert f["in_domain"].all() and not f["any"].any()
    f = r.validity(m, m, 0.05, 0.05, 300.0)
    assert f["phi_low"].all()
    f = r.validity(m, m, 0.155, 0.155, 5e4)  # far above the seed's 8 m/s
    assert f["energy_high"].all() and not f["energy_low"].any()
    f = r.validity(m, m, 0.155, 0.155, 0.01)  # hit-and-stick uses no table
    assert f["branch"][()] == 0 and not f["any"].any()
    lines = r.validity_summary(r.validity(m, m, [1.0, 0.155], 0.155, 300.0))
    assert "phi_high" in lines and "50.00 %" in lines


def test_masses_below_a_monomer(r):
    with pytest.raises(ValueError, match="below one monomer"):
        r.evaluate(1e-12, 1e-9, 0.2, 0.2, 100.0)
    out = r.evaluate([1e-12, 1e-11], 1e-9, 0.2, 0.2, 100.0, below_monomer="monomer")
    assert out["below_monomer"].tolist() == [True, False]
    ref = r.evaluate(r.m0, 1e-9, 0.2, 0.2, 100.0)
    assert out["E"][0] == ref["E"]
    with pytest.raises(ValueError, match="below_monomer"):
        r.evaluate(1e-12, 1e-9, 0.2, 0.2, 100.0, below_monomer="drop")


def test_kernel_takes_dustpy_shaped_velocities(r):
    grid = np.logspace(-12, -8, 9)  # starts below a quartz monomer
    v = np.stack([np.full((9, 9), 50.0), np.full((9, 9), 600.0)])
    K, branch, dom = r.kernel(grid, 0.155, v, below_monomer="monomer")
    assert K.shape == (2, 9, 9, 9) and branch.shape == (2, 9, 9)
    np.testing.assert_allclose(K.sum(axis=-1), (grid[:, None] + grid[None, :])[None].repeat(2, 0), rtol=1e-12)
    assert (branch[1] != branch[0]).any()  # the velocity per cell is used
    # the cell at 600 cm/s, on the bins above a monomer, is the plain (n, n) kernel there (its
    # lowest bin collecting what the longer grid puts below it)
    K1, b1, _ = r.kernel(grid[2:], 0.155, 600.0)
    sub = K[1, 2:, 2:, 2:].copy()
    sub[..., 0] += K[1, 2:, 2:, :2].sum(-1)
    np.testing.assert_allclose(sub, K1, rtol=1e-12, atol=1e-30)
    np.testing.assert_array_equal(branch[1, 2:, 2:], b1)
    with pytest.raises(ValueError, match="shape"):
        r.kernel(grid, 0.155, v[:, :-1])


def test_sample_many(r):
    m1 = np.array([500.0, 1000.0, 2000.0]) * r.m0
    f = r.sample_many(m1, 1000 * r.m0, 0.155, 0.155, 500.0, seed=5)
    for k in range(3):
        tot = f["monomers"][f["collision"] == k].sum()
        assert tot == round(m1[k] / r.m0) + 1000
        one = r.sample(m1[k], 1000 * r.m0, 0.155, 0.155, 500.0, seed=5 + k)
        np.testing.assert_array_equal(f["monomers"][f["collision"] == k], one["monomers"])
    assert f["branch"].shape == (3,)


def test_monomer_radius(r):
    big = Recipe(monomer_radius=2 * 6e-5)
    assert big.m0 == pytest.approx(8 * r.m0, rel=1e-12)
    assert big.E_roll == pytest.approx(2 * r.E_roll, rel=1e-12)  # E_roll ~ R
    with pytest.raises(ValueError, match="monomer_radius"):
        Recipe(monomer_radius=-1.0)


def test_bin_masses_edges(r):
    e = log_grid_edges([1e-11, 1e-10, 1e-9])
    B = r.bin_masses(1e-9, 1e-9, 0.155, 0.155, 500.0, e)
    assert B.sum() == pytest.approx(2e-9, rel=1e-12)


def test_sample_many_is_the_compiled_loop(r):
    """One compiled call for many collisions, each the same as sample(..., seed + k)."""
    from sand._sand import recipe as compiled
    assert hasattr(compiled.Recipe, "sample_many")
    f = r.sample_many(np.full(50, 1500 * r.m0), 1000 * r.m0, 0.155, 0.155, 600.0, seed=11)
    assert np.bincount(f["collision"], weights=f["monomers"]).tolist() == [2500.0] * 50
    with pytest.raises(ValueError, match="element 1"):
        r.sample_many([1e-9, -1.0], 1e-9, 0.155, 0.155, 600.0)
