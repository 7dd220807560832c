"""Tests of the `sand` Python package (ctest -L python, or:
PYTHONPATH=build/python SAND_BINARY=build/sand /usr/bin/python3 -m pytest tests/python)."""
import bisect
import json
import math
import os
import subprocess
import tempfile
import threading
import time

import numpy as np
import pytest

import sand

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SAND = os.environ.get("SAND_BINARY", "")


def need_cli():
    if not SAND or not os.path.exists(SAND):
        pytest.skip("sand binary not given (SAND_BINARY)")


def cli_json(*args):
    out = subprocess.run([SAND, *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


# --- materials and contact models ------------------------------------------------------------

def test_quartz_derived_constants_follow_their_formulas():
    q = sand.Material.quartz()
    r, rho, gamma, E, nu = q.radius, q.density, q.surface_energy, q.youngs_modulus, q.poisson_ratio
    R = r / 2
    assert q.m0 == pytest.approx(4 / 3 * math.pi * r**3 * rho, rel=1e-14)
    assert q.F_c == pytest.approx(3 * math.pi * gamma * R, rel=1e-14)
    assert q.E_roll == pytest.approx(6 * math.pi**2 * gamma * R * q.xi_crit, rel=1e-14)
    e_star = E / (2 * (1 - nu**2))
    a0 = (9 * math.pi * gamma * R**2 / e_star) ** (1 / 3)
    assert q.a0 == pytest.approx(a0, rel=1e-12)
    assert q.delta_c == pytest.approx(a0**2 / (2 * 6 ** (1 / 3) * R), rel=1e-12)
    assert q.derived["F_c"] == q.F_c and q.derived["mass"] == q.m0
    ice = sand.Material.ice()
    assert ice.name == "ice" and ice.m0 != q.m0
    assert sand.Material().name == "quartz"


def test_material_from_toml_and_validation(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('name = "test"\nradius = "1um"\ndensity = 2.0\nsurface_energy = 20.0\nyoungs_modulus = 1e11\n'
                 'poisson_ratio = 0.2\nxi_crit = "2nm"\n')
    m = sand.Material.from_toml(str(p))
    assert m.name == "test" and m.radius == pytest.approx(1e-4) and m.xi_crit == pytest.approx(2e-7)
    assert m.m0 == pytest.approx(4 / 3 * math.pi * 1e-12 * 2.0, rel=1e-12)
    assert m.to_dict()["name"] == "test"
    m.radius = -1.0
    with pytest.raises(ValueError, match="radius"):
        m.validate()
    with pytest.raises(ValueError, match="radius"):
        m.F_c
    with pytest.raises(ValueError, match="marble"):
        sand.Material.by_name("marble")


def test_contact_models():
    models = sand.contact_models()
    names = [m["name"] for m in models]
    # the registry's list, as the command line gives it (sand models --json): no list kept here
    binary = os.environ.get("SAND_BINARY", "")
    if binary and os.path.exists(binary):
        cli = json.loads(subprocess.run([binary, "models", "--json"], capture_output=True, text=True, check=True).stdout)
        assert names == [m["name"] for m in cli["models"]]
    assert {"jkr", "first-contact-every"} <= set(names)  # the two the docs build on
    assert all(m["summary"] for m in models)
    assert [m["name"] for m in models if m["default"]] == [sand.parse_contact_model("pd09")]
    for n in names:
        assert sand.parse_contact_model(n) == n
    with pytest.raises(ValueError, match="model"):
        sand.parse_contact_model("hertz")
    q = sand.Material.quartz()
    assert sand.model_energies("jkr")["first_contact_energy"] == 0.0
    fc = sand.model_energies("first-contact", q)
    # E_fc = E_br - 0.9355 F_c delta_c (docs/contact-models.md), to the printed digits
    assert fc["first_contact_energy"] == pytest.approx(q.E_br - 0.9355 * q.F_c * q.delta_c, rel=1e-3)
    assert sand.model_energies("first-contact-every")["every_contact"] is True


# --- aggregates ------------------------------------------------------------------------------

def pair_distances(x):
    return np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)


def test_generate_is_reproducible_and_measured_like_numpy():
    a = sand.generate("tpca", 60, seed=3, df=1.8, kf=1.3)
    b = sand.generate("tpca", 60, seed=3, df=1.8, kf=1.3)
    c = sand.generate("tpca", 60, seed=4, df=1.8, kf=1.3)
    assert a.positions.shape == (60, 3) and a.positions.dtype == np.float64
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)
    m = sand.measure(a)
    x, r = a.positions, a.radius
    assert m["n"] == 60
    rg = np.sqrt(((x - x.mean(axis=0)) ** 2).sum(axis=1).mean())
    assert m["r_g"] == pytest.approx(rg, rel=1e-12)
    # tpca holds N = kf (R_g / a)^df exactly (point-mass convention)
    assert 60 == pytest.approx(1.3 * (rg / r) ** 1.8, rel=1e-6)
    d = pair_distances(x)
    touching = (d <= 2 * r * (1 + 1e-6)).sum() - 60
    assert m["coordination"] == pytest.approx(touching / 60, rel=1e-12)
    assert m["phi_sigma"] == pytest.approx(60 * (r / m["r_sigma"]) ** 3, rel=1e-12)
    assert m["r_out"] >= np.max(np.linalg.norm(x - x.mean(axis=0), axis=1))
    # a bare array with its radius gives the same; the seed turns the directions only
    m2 = sand.measure(x, radius=r)
    assert m2["phi_sigma"] == m["phi_sigma"]
    assert "cm" in m["units"]
    for method in ("pca", "bcca", "bam1"):
        g = sand.generate(method, 16, seed=2)
        assert len(g) == 16 and np.isfinite(g.positions).all()


def test_xyz_roundtrip_and_errors(tmp_path):
    a = sand.generate("pca", 30, seed=5)
    p = tmp_path / "a.xyz"
    sand.write_xyz(p, a)
    b = sand.read_xyz(p)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert b.radius == a.radius
    if SAND and os.path.exists(SAND):
        j = cli_json("measure", str(p), "--json")
        m = sand.measure(b)
        assert j["n"] == m["n"] and j["phi_sigma"] == pytest.approx(m["phi_sigma"], rel=1e-12)
        assert j["r_g"] == pytest.approx(m["r_g"], rel=1e-12)
    bad = tmp_path / "bad.xyz"
    bad.write_text(p.read_text().replace("Si", "Si nan", 1))
    with pytest.raises(ValueError, match="bad.xyz"):
        sand.read_xyz(bad)


@pytest.mark.parametrize("x,kw,word", [
    (np.zeros((4, 2)), {"radius": 1e-4}, "shape"),
    (np.zeros((0, 3)), {"radius": 1e-4}, "no monomers"),
    (np.array([[0, 0, 0], [np.nan, 0, 0]]), {"radius": 1e-4}, "not finite"),
    (np.zeros((2, 3)) + [[0, 0, 0], [2e-4, 0, 0]], {"radius": -1e-4}, "radius"),
    (np.zeros((1, 3)), {}, "radius"),
])
def test_measure_bad_input_names_the_argument(x, kw, word):
    with pytest.raises(ValueError, match=word):
        sand.measure(x, **kw)


def test_ase_roundtrip():
    ase = pytest.importorskip("ase")
    a = sand.generate("pca", 12, seed=1)
    atoms = sand.to_ase(a)
    assert isinstance(atoms, ase.Atoms) and len(atoms) == 12
    np.testing.assert_allclose(atoms.get_positions(), a.positions * 1e8, rtol=1e-15)
    b = sand.from_ase(atoms)
    np.testing.assert_allclose(b.positions, a.positions, rtol=1e-14)
    assert b.radius == a.radius
    assert sand.measure(atoms)["n"] == 12  # ase.Atoms accepted directly


# --- collisions ------------------------------------------------------------------------------

def test_collide_matches_the_cli_and_returns_consistent_arrays():
    need_cli()
    A, B = "pca:n=15,seed=3", "pca:n=15,seed=4"
    r = sand.collide(A, B, v="0.2m/s", b_frac=0.3, seed=2, model="jkr")
    j = cli_json("collide", A, B, "--v", "0.2m/s", "--b-frac", "0.3", "--seed", "2", "--model", "jkr", "--json")
    for key in ("N1", "N2", "E", "E_over_N_Ebr", "b", "classification", "n_fragments", "steps", "settle_reason",
                "contacts_made"):
        assert r[key] == j[key], key
    assert [f["n"] for f in r["fragments"]] == [f["n"] for f in j["fragments"]]
    assert r["energy"]["final"]["total"] == pytest.approx(j["energy"]["final"]["total"], rel=1e-12)
    assert r["model"]["name"] == "jkr" and r["inputs"]["engine"]["model"] == "jkr"
    n = r["N1"] + r["N2"]
    assert r["positions"].shape == (n, 3) and r["velocities"].shape == (n, 3)
    assert r["initial_positions"].shape == (n, 3)
    # the labels count the record's fragments, largest first
    counts = np.bincount(r["fragment"], minlength=r["n_fragments"])
    assert list(counts) == [f["n"] for f in r["fragments"]]
    assert (r["origin"][: r["N1"]] == 0).all() and (r["origin"][r["N1"]:] == 1).all()
    for k, f in enumerate(r["fragments"]):
        v = r["velocities"][r["fragment"] == k].mean(axis=0)
        np.testing.assert_allclose(v, f["velocity"], rtol=1e-9, atol=1e-9 * np.abs(v).max())


def test_read_record_gives_back_the_record_and_names_what_is_missing():
    r = sand.collide("pca:n=12,seed=3", "pca:n=12,seed=4", v="0.5m/s", seed=2, arrays=False)
    assert sand.read_record(r) == r  # the dict is the record's serializer's, read back unchanged
    line = json.dumps(r)
    assert sand.read_record(line) == r
    with open(os.path.join(SOURCE, "data", "studies", "results", "calibration-scan", "beta0.4-local.jsonl")) as f:
        committed = json.loads(f.readline())
    assert sand.read_record(committed) == committed
    bad = dict(r)
    del bad["N1"]
    with pytest.raises(sand.Error, match="no monomer count N1"):
        sand.read_record(bad)
    bad = json.loads(line)
    del bad["fragments"][0]["n"]
    with pytest.raises(sand.Error, match=r"fragment 0 \(counting from 0\) has no monomer count n"):
        sand.read_record(bad)
    with pytest.raises(sand.Error, match="not valid JSON"):
        sand.read_record("{")


def test_collide_arrays_in_equal_files_in(tmp_path):
    a = sand.generate("pca", 12, seed=7)
    b = sand.generate("pca", 14, seed=8)
    pa, pb = tmp_path / "a.xyz", tmp_path / "b.xyz"
    sand.write_xyz(pa, a)
    sand.write_xyz(pb, b)
    from_arrays = sand.collide(a.positions, b, v=10.0, seed=5, arrays=False)
    from_files = sand.collide(pa, str(pb), v="0.1m/s", seed=5, arrays=False)
    assert "positions" not in from_arrays
    assert from_arrays["inputs"]["projectile"]["in_memory"] is True
    for key in ("N1", "N2", "E", "steps", "classification", "n_fragments", "contacts_made"):
        assert from_arrays[key] == from_files[key], key
    # a slow head-on pair of small aggregates sticks: one fragment holding every monomer
    assert from_arrays["n_fragments"] == 1 and from_arrays["fragments"][0]["n"] == 26


def test_progress_callback_can_stop_the_run():
    calls = []

    def stop_early(t, t_max):
        calls.append((t, t_max))
        return len(calls) < 3

    r = sand.collide("pca:n=10,seed=1", "pca:n=10,seed=2", v=20.0, progress=stop_early)
    assert len(calls) == 3 and r["settle_reason"] == "not settled: stopped by the caller"
    assert r["settled"] is False
    assert all(0 < t <= tm for t, tm in calls) and calls[0][0] < calls[2][0]


def test_progress_callback_errors_reach_the_caller():
    def boom(t, t_max):
        raise RuntimeError("boom from the callback")

    with pytest.raises(RuntimeError, match="boom from the callback"):
        sand.collide("pca:n=6,seed=1", "pca:n=6,seed=2", v=20.0, progress=boom)
    # the module is still usable afterwards
    assert sand.collide("pca:n=3,seed=1", "pca:n=3,seed=2", v=20.0, arrays=False)["N1"] == 3


def test_the_engine_runs_without_the_gil():
    # Collisions back to back until 0.3 s were spent inside them, however fast the engine is
    # (one fixed collision made the test fail once the engine got faster than its bounds).
    calls, box = [], {}

    def run():
        while sum(b - a for a, b in calls) < 0.3 and len(calls) < 1000:
            a = time.perf_counter()
            box["r"] = sand.collide("pca:n=40,seed=1", "pca:n=40,seed=2", v="0.5m/s", arrays=False)
            calls.append((a, time.perf_counter()))

    # The main thread's tick rate with nothing else running, as a yardstick (a loaded machine
    # stretches the 2 ms sleeps).
    t0 = time.perf_counter()
    for _ in range(50):
        time.sleep(0.002)
    period = (time.perf_counter() - t0) / 50
    t = threading.Thread(target=run)
    ticks = []
    t.start()
    while t.is_alive():
        time.sleep(0.002)
        ticks.append(time.perf_counter())
    assert "r" in box and box["r"]["N1"] == 40
    # The main thread's ticks that fell inside a call: with the GIL held there it could tick only
    # in the wrapper's Python around the engine (about once a call); released, at its own rate.
    starts = [a for a, _ in calls]
    during = 0
    for x in ticks:
        k = bisect.bisect_right(starts, x) - 1
        during += k >= 0 and x < calls[k][1]
    inside = sum(b - a for a, b in calls)
    expected = inside / period
    assert during >= 10 and during >= 0.3 * expected, (during, expected, len(calls), inside, period)


@pytest.mark.parametrize("kw,word", [
    ({"v": -1.0}, "v: must be positive"),
    ({"v": float("nan")}, "v: must be finite"),
    ({"v": "3 parsecs"}, "v"),
    ({"b_frac": 1.0}, "b_frac"),
    ({"model": "hertz"}, "model"),
    ({"seed": -1}, "seed"),
    ({"threads": 0}, "threads"),
    ({"material": "marble"}, "material"),
    ({"dt": 0.0}, "dt"),
    ({"progress": 3}, "progress"),
])
def test_collide_bad_input_names_the_argument(kw, word):
    with pytest.raises(ValueError, match=word):
        sand.collide("pca:n=4,seed=1", "pca:n=4,seed=2", **kw)


def test_collide_bad_arrays():
    good = sand.generate("pca", 5, seed=1).positions
    with pytest.raises(ValueError, match="a: positions must be an \\(N, 3\\)"):
        sand.collide(np.zeros((3, 2)), good)
    bad = good.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="b: position \\[2, 1\\] is not finite"):
        sand.collide(good, bad)
    with pytest.raises(ValueError, match="overlap|duplicate"):
        sand.collide(good, np.zeros((2, 3)))
    m = sand.Material.quartz()
    m.density = -1.0
    with pytest.raises(ValueError, match="density"):
        sand.collide(good, good, material=m)
    with pytest.raises(ValueError, match="radius"):
        sand.collide(sand.Aggregate(good * 2, radius=1.2e-4), good)
    with pytest.raises(ValueError, match="nope.xyz"):
        sand.collide("nope.xyz", good)


# --- studies ---------------------------------------------------------------------------------

def test_fake_sweep_and_analyse_match_the_cli(tmp_path):
    study = os.path.join(SOURCE, "data", "studies", "tiny.toml")
    out = tmp_path / "t.jsonl"
    s = sand.sweep(study, out, jobs=2, fake=0.0)
    assert s["total"] == 4 and s["done"] == 4 and s["failed"] == 0
    again = sand.sweep(study, out, jobs=1, fake=0.0)
    assert again["skipped"] == 4 and again["done"] == 0
    a = sand.analyse(out)
    assert a["collisions"] == 4 and len(a["points"]) == 2 and len(a["per_b"]) == 4
    t = a["table"]
    assert t["velocity"].dtype == np.float64 and sorted(t["velocity"]) == pytest.approx([10.0, 500.0])
    assert np.isnan(t["b_frac"]).all() and sorted(a["table_per_b"]["b_frac"]) == [0.0, 0.0, 0.5, 0.5]
    for p in a["points"]:
        assert isinstance(p["F"], np.ndarray) and p["F"].shape == p["F_m_over_m0"].shape
    if SAND and os.path.exists(SAND):
        j = cli_json("analyse", str(out), "--json")
        assert len(j["points"]) == len(a["points"])
        for pj, pp in zip(j["points"], a["points"]):
            for key in ("velocity", "q", "M_r", "largest_fraction", "collisions"):
                assert pj[key] == pp[key], key
            np.testing.assert_array_equal(np.asarray(pj["F"]), pp["F"])
    with pytest.raises(ValueError, match="slope_fit"):
        sand.analyse(out, slope_fit="eyeball")
    with pytest.raises(ValueError, match="model"):
        sand.analyse(out, model="hertz")
    with pytest.raises(ValueError, match="jobs"):
        sand.sweep(study, out, jobs=0)


def test_growth_matches_the_cli(tmp_path):
    study = os.path.join(SOURCE, "data", "studies", "tiny.toml")
    out = tmp_path / "t.jsonl"
    sand.sweep(study, out, jobs=1, fake=0.0)
    g = sand.growth(out, bootstrap=50)
    assert len(g["curves"]) >= 1
    c = g["curves"][0]
    assert [p["velocity"] for p in c["points"]] == sorted(p["velocity"] for p in c["points"])
    for p in c["points"]:
        assert -1.0 - 1e-12 <= p["f_gro"] <= 1.0 + 1e-12
        assert p["f_gro_lo"] <= p["f_gro"] + 1e-12 and p["f_gro"] <= p["f_gro_hi"] + 1e-12
    if SAND and os.path.exists(SAND):
        j = cli_json("growth", str(out), "--json", "--bootstrap", "50")
        assert [p["f_gro"] for p in j["curves"][0]["points"]] == [p["f_gro"] for p in c["points"]]
        assert j["curves"][0]["threshold"] == c["threshold"]
    with pytest.raises(ValueError, match="bootstrap"):
        sand.growth(out, bootstrap=-1)
    with pytest.raises(FileNotFoundError):
        sand.growth(tmp_path / "gone.jsonl")


def test_recipe_is_folded_in():
    r = sand.recipe.Recipe()
    assert r.m0 == pytest.approx(sand.Material.quartz().m0, rel=1e-14)
    out = r.evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)
    assert sand.recipe.BRANCHES[int(out["branch"])] == "mass-ratio"  # the shipped tables over the ratio
    out = sand.recipe.Recipe(branch="seed").evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)
    assert sand.recipe.BRANCHES[int(out["branch"])] == "global"
    with pytest.raises(ValueError, match="m1"):
        r.evaluate(-1.0, 1e-9, 0.1, 0.1, 100.0)
    import sand_recipe
    assert sand_recipe.Recipe().m0 == r.m0


def test_help_reads_like_the_cli():
    doc = sand.collide.__doc__
    for word in ("b_frac", "[0, 1)", "cm/s", "pd09", "seed", "GIL"):
        assert word in doc
    assert "[cm]" in sand.measure.__doc__ and "erg" in sand.model_energies.__doc__


def test_recipe_scalars_give_scalars_and_strings_carry_units():
    r = sand.recipe.Recipe()
    out = r.evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)
    assert out["E"].shape == () and out["branch"].shape == ()
    arr = r.evaluate(np.full(3, 1000 * r.m0), 1000 * r.m0, 0.155, 0.155, 200.0)
    assert arr["E"].shape == (3,)
    # strings with units, as on the command line: the same collision
    m = f"{1000 * r.m0!r}g"
    u = r.evaluate(m, m, "0.155", 0.155, "2m/s")
    assert float(u["E"]) == pytest.approx(float(out["E"]), rel=1e-12)
    assert r.validity(m, m, 0.155, 0.155, "2m/s")["any"].shape == ()
    assert r.sample(m, m, 0.155, 0.155, "2m/s", seed=3)["monomers"].sum() == 2000
    assert sand.recipe.Recipe(monomer_radius="0.6um").m0 == pytest.approx(r.m0, rel=1e-12)
    with pytest.raises(ValueError, match="v"):
        r.evaluate(m, m, 0.155, 0.155, "2 furlongs")


def test_log_grid_edges_is_an_array():
    e = sand.recipe.log_grid_edges(np.logspace(-9, -6, 4))
    assert isinstance(e, np.ndarray) and e.shape == (5,)
    np.testing.assert_allclose(e[1:-1], np.sqrt(np.logspace(-9, -6, 4)[:-1] * np.logspace(-9, -6, 4)[1:]))


def test_a_missing_file_raises_file_not_found(tmp_path):
    gone = tmp_path / "gone"
    calls = [lambda: sand.read_xyz(gone / "a.xyz"),
             lambda: sand.Material.from_toml(str(gone / "m.toml")),
             lambda: sand.analyse(gone / "r.jsonl"),
             lambda: sand.sweep(gone / "s.toml", tmp_path / "o.jsonl"),
             lambda: sand.collide(str(gone / "a.xyz"), "tpca:n=3"),
             lambda: sand.recipe.read_table(gone / "t.csv"),
             lambda: sand.recipe.Recipe(material=str(gone / "m.toml"))]
    for call in calls:
        with pytest.raises(FileNotFoundError, match="gone") as e:
            call()
        assert isinstance(e.value, sand.Error)  # what callers caught before still catches it
        assert e.value.filename.startswith(str(gone))


# --- the recipe over the mass ratio (issue 26) ---------------------------------------------------

def _ratio_table_text(quantity, f):
    """A 'sand-recipe-table 2' text of f(r, x, phi) on r = 1/64, 1/8, 1 (log), x = E/(N_mu E_br)
    = 1e-4 .. 1e4 (log), phi = 0.05, 0.5."""
    rs, xs, ps = [1 / 64, 1 / 8, 1.0], [1e-4, 1e-2, 1.0, 1e2, 1e4], [0.05, 0.5]
    lines = ["# sand-recipe-table 2", f"# quantity: {quantity}", "# outer_axes: mass_ratio", "# mass_ratio_scale: log",
             "# row_axis: E_over_Nmu_Ebr", "# row_scale: log", "# col_axis: phi_ini",
             "mass_ratio,E_over_Nmu_Ebr," + ",".join(repr(p) for p in ps)]
    for r in rs:
        for x in xs:
            lines.append(",".join([repr(r), repr(x)] + [repr(f(r, x, p)) for p in ps]))
    return "\n".join(lines) + "\n"


def test_recipe_reads_the_mass_ratio_tables_between_their_nodes(tmp_path):
    import shutil
    src = os.path.join(SOURCE, "data", "recipe")
    for n in os.listdir(src):
        if n.endswith(".csv"):
            shutil.copy(os.path.join(src, n), tmp_path / n)
    (tmp_path / "mass-ratio").mkdir()
    lin = {"q": (-0.5, 0.1, -0.05, 0.2), "M_r": (0.3, -0.05, 0.02, 0.0), "M_G": (0.6, 0.1, -0.01, 0.1),
           "sigma_G": (0.1, 0.0, 0.0, 0.05), "phi_ratio": (1.0, 0.02, 0.01, -0.1), "transferred_mass": (0.2, -0.1, 0, 0)}
    def f(c):
        return lambda r, x, p: c[0] + c[1] * math.log10(r) + c[2] * math.log10(x) + c[3] * p
    for q, c in lin.items():
        (tmp_path / "mass-ratio" / f"{q}.csv").write_text(_ratio_table_text(q, f(c)))
    r = sand.recipe.Recipe(tables=str(tmp_path), size_monomers=1000)
    assert r.mass_ratio_range == pytest.approx((1 / 64, 1.0))
    m_large = 1000 * r.m0
    ratio, x, phi = 1 / 20, 31.0, 0.3        # between the nodes in every axis
    v = math.sqrt(2 * x * r.E_br / r.m0)     # E/(N_mu E_br) = m0 v^2 / (2 E_br)
    out = r.evaluate(ratio * m_large, m_large, phi, phi, v)
    assert sand.recipe.BRANCHES[int(out["branch"])] == "mass-ratio"
    # M_G (the seed's global quantity, registry axis E/(N E_br)) is read between the slices 1/64
    # and 1/8 along constant E/N: at slice r_i the row is x g(ratio) / g(r_i), g = r / (1 + r)^2
    g = lambda q: q / (1 + q) ** 2
    w = math.log(ratio * 64) / math.log(8)
    along = (1 - w) * f(lin["M_G"])(1 / 64, x * g(ratio) / g(1 / 64), phi) + w * f(lin["M_G"])(1 / 8, x * g(ratio) / g(1 / 8), phi)
    assert float(out["M_G"]) == pytest.approx(along, rel=1e-9)
    assert abs(along - f(lin["M_G"])(ratio, x, phi)) > 1e-4  # the line matters here
    assert float(out["transferred_mass"]) == pytest.approx(f(lin["transferred_mass"])(ratio, x, phi), rel=1e-9)
    assert math.isnan(float(out["p_bouncing"]))
    seed = sand.recipe.Recipe(tables=str(tmp_path), size_monomers=1000, branch="seed")
    assert seed.mass_ratio_range is None
    assert sand.recipe.BRANCHES[int(seed.evaluate(ratio * m_large, m_large, phi, phi, v)["branch"])] == "local"
    with pytest.raises(ValueError, match="branch"):
        sand.recipe.Recipe(tables=str(tmp_path), size_monomers=1000, branch="global")
    names = [q["name"] for q in sand.recipe.QUANTITIES]
    assert names[:6] == ["q", "M_r", "M_G", "sigma_G", "phi_ratio", "ejected_mass"] and "p_sticking" in names
    t = sand.recipe.read_table(tmp_path / "mass-ratio" / "M_G.csv")
    assert t["values"].shape == (3, 5, 2) and t["outer"][0]["name"] == "mass_ratio"
    if SAND and os.path.exists(SAND):
        j = cli_json("recipe", "--tables", str(tmp_path), "--m1", repr(ratio * m_large), "--m2", repr(m_large),
                     "--phi1", "0.3", "--phi2", "0.3", "--v", repr(v), "--json")
        assert j["branch"] == "mass-ratio" and j["M_G"] == pytest.approx(float(out["M_G"]), rel=1e-12)
        assert j["inputs"]["mass_ratio_tables"]["mass_ratio_min"] == pytest.approx(1 / 64)
        assert j["quantities"]["transferred_mass"] == pytest.approx(float(out["transferred_mass"]), rel=1e-12)
        j2 = cli_json("recipe", "--tables", str(tmp_path), "--m1", repr(ratio * m_large), "--m2", repr(m_large),
                      "--phi1", "0.3", "--phi2", "0.3", "--v", repr(v), "--json", "--branch", "seed")
        assert j2["branch"] == "local" and j2["inputs"]["mass_ratio_tables"] is None


def test_the_shipped_recipe_interpolates_in_the_quartz_tables_over_the_mass_ratio():
    """data/recipe/mass-ratio (docs/mass-ratio.md): the default recipe takes the mass-ratio branch,
    gives the table's value at a node and interpolates in log ratio between two nodes."""
    r = sand.recipe.Recipe()
    assert r.mass_ratio_range == pytest.approx((0.001, 1.0))
    t = sand.recipe.read_table(os.path.join(SOURCE, "data", "recipe", "mass-ratio", "M_G.csv"))
    ratios = list(t["outer"][0]["values"])
    assert ratios == pytest.approx([0.001, 1 / 64, 1 / 16, 1 / 8, 1 / 4, 1 / 2, 1.0])
    i, j, k = ratios.index(0.25), 2, 0       # ratio node 1/4, the third energy row, the first class
    x, phi = t["rows"][j], t["cols"][k]
    m_large = 1000 * r.m0
    v = math.sqrt(2 * x * r.E_br / r.m0)     # E/(N_mu E_br) = m0 v^2 / (2 E_br)
    lo, hi, mid = (r.evaluate(q * m_large, m_large, phi, phi, v) for q in (0.25, 0.5, 0.35))
    for out in (lo, hi, mid):
        assert sand.recipe.BRANCHES[int(out["branch"])] == "mass-ratio"
    assert float(lo["M_G"]) == pytest.approx(t["values"][i, j, k], rel=1e-9)
    assert float(hi["M_G"]) == pytest.approx(t["values"][i + 1, j, k], rel=1e-9)
    assert float(lo["M_G"]) != float(hi["M_G"])
    w = math.log(0.35 / 0.25) / math.log(2.0)
    # the quantities on E/(N_mu E_br) along the row: the node values at the same velocity
    for q in ("largest_over_target", "p_erosion", "p_fragmentation"):
        assert float(mid[q]) == pytest.approx((1 - w) * float(lo[q]) + w * float(hi[q]), rel=1e-9, abs=1e-12)
    # M_G, M_r (E/(N E_br)) along constant E/N: the nodes at the velocities with the query's E/N
    g = lambda q: q / (1 + q) ** 2
    lo_n, hi_n = (r.evaluate(q * m_large, m_large, phi, phi, v * math.sqrt(g(0.35) / g(q))) for q in (0.25, 0.5))
    assert float(lo_n["E_over_N_Ebr"]) == pytest.approx(float(mid["E_over_N_Ebr"]), rel=1e-12)
    for q in ("M_G", "M_r"):
        assert float(mid[q]) == pytest.approx((1 - w) * float(lo_n[q]) + w * float(hi_n[q]), rel=1e-9, abs=1e-12)
    seed = sand.recipe.Recipe(branch="seed")
    assert sand.recipe.BRANCHES[int(seed.evaluate(0.35 * m_large, m_large, phi, phi, v)["branch"])] in ("global", "local")


@pytest.mark.parametrize("call,word", [
    (lambda: sand.measure(np.zeros((1, 3)), radius=1e-4, area="blobs"), "area: expected 'exact' or 'pixel'"),
    (lambda: sand.generate("nope", 10, seed=1), "method: unknown generator 'nope'"),
    (lambda: sand.generate("tpca", 10, seed=1, df=5.0), "df must be in \\[1, 3\\]"),
    (lambda: sand.collide("pca:n=4,seed=1", "pca:n=4,seed=2", dt_fraction=2.0), "dt_fraction: must be in"),
    (lambda: sand.collide("pca:n=4,seed=1", "pca:n=4,seed=2", tvis=1e7), "tvis: must be in"),
    (lambda: sand.model_energies("hertz"), "model: unknown contact model 'hertz'"),
])
def test_library_messages_name_the_python_argument(call, word):
    # The checks live in the library; their messages name the parameter, never a CLI flag.
    with pytest.raises(ValueError, match=word) as e:
        call()
    assert "--" not in str(e.value), str(e.value)
