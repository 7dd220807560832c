"""Tests of the sand_recipe Python module (run by ctest -L recipe, or:
PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/recipe)."""
import json
import math
import os
import subprocess
import tempfile

import numpy as np
import pytest

import sand_recipe as sr

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SAND = os.environ.get("SAND_BINARY", "")


@pytest.fixture(scope="module")
def r():
    # the seed's rule: these tests are of the seed's recipe, and data/recipe also holds the
    # tables over the mass ratio (mass-ratio/), which the default rule would take first
    return sr.Recipe(branch="seed")


def test_scales_are_the_seed_quartz(r):
    assert r.material == "quartz"
    assert r.m0 == pytest.approx(4 / 3 * math.pi * 6e-5**3 * 2.65, rel=1e-14)
    assert r.E_roll == pytest.approx(6 * math.pi**2 * 25 * 3e-5 * 2e-7, rel=1e-14)
    assert r.E_br == pytest.approx(1.310e-8, abs=0.0005e-8)


def test_inputs_broadcast_and_energies_follow_their_formulas(r):
    m1 = r.m0 * np.array([[1.0], [10.0], [1000.0]])  # (3, 1)
    m2 = r.m0 * np.array([1000.0, 2000.0, 5000.0, 1e4])  # (4,)
    v = np.array([1.0, 100.0, 300.0, 800.0])
    out = r.evaluate(m1, m2, 0.13, 0.13, v)
    assert out["E"].shape == (3, 4)
    assert out["branch"].dtype == np.int8 and out["in_domain"].dtype == bool
    mu = m1 * m2 / (m1 + m2)
    E = 0.5 * mu * v**2
    N = (m1 + m2) / r.m0
    Nmu = (m1 / r.m0) * (m2 / r.m0) / N
    np.testing.assert_allclose(out["E"], E, rtol=1e-14)
    np.testing.assert_allclose(out["E_over_N_Ebr"], E / (N * r.E_br), rtol=1e-14)
    np.testing.assert_allclose(out["E_over_N_Eroll"], E / (N * r.E_roll), rtol=1e-14)
    np.testing.assert_allclose(out["E_over_Nmu_Ebr"], E / (Nmu * r.E_br), rtol=1e-14)
    # selection rule of the seed, written out
    ratio = np.minimum(m1, m2) / np.maximum(m1, m2)
    expect = np.where(E < 5 * r.E_roll, 0, np.where((ratio > 0.1) | (E > 5 * N * r.E_br), 2, 1))
    np.testing.assert_array_equal(out["branch"], expect)
    assert set(np.unique(out["branch"])) == {0, 1, 2}


def test_seed_first_column_from_python(r):
    m = 1000 * r.m0
    v = np.array([0.05, 0.3, 0.5, 0.75, 1, 2, 4, 6, 8]) * 100
    printed = np.array([5.72e-4, 2.06e-2, 5.72e-2, 1.29e-1, 2.29e-1, 9.15e-1, 3.66, 8.24, 14.6])
    got = r.evaluate(m, m, 0.155, 0.155, v)["E_over_N_Ebr"]
    # three significant digits, as printed
    np.testing.assert_array_equal(np.array([float(f"{x:.2e}") for x in got]), printed)


def test_matches_the_cli(r):
    if not SAND or not os.path.exists(SAND):
        pytest.skip("sand binary not given (SAND_BINARY)")
    m = 1000 * r.m0
    out = subprocess.run([SAND, "recipe", "--m1", repr(m), "--m2", repr(m), "--phi1", "0.155", "--phi2", "0.155",
                          "--v", "2m/s", "--json", "--branch", "seed"], capture_output=True, text=True, check=True)
    j = json.loads(out.stdout)
    py = r.evaluate(m, m, 0.155, 0.155, 200.0)
    assert j["branch"] == sr.BRANCHES[int(py["branch"])] == "global"
    for key in ("E", "E_over_N_Ebr", "E_over_N_Eroll", "q", "M_r", "M_G", "sigma_G", "phi_ratio", "ejected_mass"):
        assert j[key] == pytest.approx(float(py[key]), rel=1e-14), key
    assert j["in_domain"] is True
    assert j["program"]["program"] == "sand"
    assert j["inputs"]["material"]["name"] == "quartz"


def test_bin_masses_conserve_mass(r):
    rng = np.random.default_rng(7)
    n = 500
    m1 = r.m0 * 10 ** rng.uniform(0, 5, n)
    m2 = r.m0 * 10 ** rng.uniform(0, 5, n)
    v = 10 ** rng.uniform(0, 3.3, n)
    centres = r.m0 * np.logspace(0, 5.5, 80)
    edges = np.array(sr.log_grid_edges(list(centres)))
    b = r.bin_masses(m1, m2, 0.13, 0.16, v, edges)
    assert b.shape == (n, len(edges) - 1) == (n, 80)
    np.testing.assert_allclose(b.sum(axis=1), m1 + m2, rtol=1e-12)
    assert (b >= -1e-15 * (m1 + m2)[:, None]).all()


def test_kernel_and_npy_export(r):
    centres = r.m0 * np.logspace(0, 4, 15)
    K, branch, dom = r.kernel(centres, 0.155, 300.0)
    assert K.shape == (15, 15, 15) and branch.shape == (15, 15) and dom.shape == (15, 15)
    np.testing.assert_allclose(K.sum(axis=2), centres[:, None] + centres[None, :], rtol=1e-12)
    tiny = 1e-12 * K.max()  # bins that hold almost nothing are differences of nearly equal sums
    np.testing.assert_allclose(K, K.transpose(1, 0, 2), rtol=1e-12, atol=tiny)  # symmetric in the pair
    if SAND and os.path.exists(SAND):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "k.npy")
            grid = f"{centres[0]!r}:{centres[-1]!r}:15"
            subprocess.run([SAND, "recipe", "--kernel", path, "--grid", grid, "--phi1", "0.155", "--v", "300",
                            "--branch", "seed"],
                           check=True, capture_output=True)
            Kc = np.load(path)
            assert Kc.dtype == np.float64 and Kc.shape == (15, 15, 15)
            np.testing.assert_allclose(Kc, K, rtol=1e-12, atol=tiny)
            np.testing.assert_array_equal(np.load(os.path.join(d, "k_branch.npy")), branch)


def test_sampling_conserves_monomers_and_is_reproducible(r):
    m = 5000 * r.m0
    for v in (1.0, 300.0, 800.0):
        a = r.sample(m, m, 0.155, 0.155, v, seed=11)
        assert int(a["monomers"].sum()) == 10000
        b = r.sample(m, m, 0.155, 0.155, v, seed=11)
        np.testing.assert_array_equal(a["monomers"], b["monomers"])
    f = r.sample(r.m0, 1000 * r.m0, 0.09, 0.09, 400.0, seed=2)
    assert f["branch"] == "local" and int(f["monomers"].sum()) == 1001
    small = f["component"] == 0
    np.testing.assert_allclose(f["phi"][small], np.minimum(1.0, f["monomers"][small] ** (-1 / 3)), rtol=1e-15)


@pytest.mark.parametrize("args,word", [
    ((-1.0, 1e-9, 0.1, 0.1, 100.0), "m1"),
    ((1e-9, np.nan, 0.1, 0.1, 100.0), "m2"),
    ((1e-9, 1e-9, 0.0, 0.1, 100.0), "phi1"),
    ((1e-9, 1e-9, 0.1, 1.01, 100.0), "phi2"),
    ((1e-9, 1e-9, 0.1, 0.1, np.nan), "v must be"),
])
def test_bad_input_names_the_argument(r, args, word):
    with pytest.raises(ValueError, match=word):
        r.evaluate(*args)


def test_bad_material_and_tables():
    with pytest.raises(ValueError, match="marble"):
        sr.Recipe(material="marble")
    with pytest.raises(ValueError, match="cannot open"):
        sr.Recipe(tables="/nonexistent")


def test_table_write_read_roundtrip_and_errors():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "global_q.csv")
        rows = np.array([1e-3, 0.1, 10.0])
        cols = np.array([0.1, 0.2])
        vals = np.array([[0.0, 0.1], [-0.3, -0.2], [-1 / 3, -0.9]])
        sr.write_table(path, "q", "E_over_N_Ebr", rows, cols, vals, meta={"source": "pytest", "mass_ratio": "1"})
        t = sr.read_table(path)
        np.testing.assert_array_equal(t["rows"], rows)
        np.testing.assert_array_equal(t["cols"], cols)
        np.testing.assert_array_equal(t["values"], vals)
        assert t["meta"]["source"] == "pytest" and t["row_scale"] == "log"
        with open(path) as f:
            text = f.read().replace("-0.2", "abc")
        with open(path, "w") as f:
            f.write(text)
        with pytest.raises(ValueError, match=r"global_q.csv:\d+:3: 'abc' is not a number"):
            sr.read_table(path)
    with pytest.raises(ValueError, match="strictly increasing"):
        sr.write_table(os.path.join(tempfile.gettempdir(), "never.csv"), "q", "E_over_N_Ebr",
                       np.array([1.0, 1.0]), np.array([0.1]), np.zeros((2, 1)))


def test_seed_tables_read_from_python():
    t = sr.read_table(os.path.join(SOURCE, "data", "recipe", "local_ejected_mass.csv"))
    assert t["row_axis"] == "E_over_Nmu_Ebr" and t["values"].shape == (6, 4)
    assert t["values"][5, 1] == 148.0
