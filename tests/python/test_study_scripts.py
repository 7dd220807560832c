"""The statistics of scripts/mass_ratio_ends.py (the comparison of the mass-ratio axis's ends with
the reproduction's studies): z per cell and the summary that tells agreement from a bias."""
import importlib.util
import math
import os

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def load(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(SOURCE, "scripts", name + ".py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def point(value, lo, hi):
    return {"M_G": value, "interval": {"M_G": [lo, hi]}}


def test_z_is_the_difference_over_the_half_widths_in_quadrature():
    ends = load("mass_ratio_ends")
    # half-widths 0.3 and 0.4: combined 0.5; difference 0.25 -> z = 0.5
    assert math.isclose(ends.z_score(point(1.25, 0.95, 1.55), point(1.0, 0.6, 1.4), "M_G"), 0.5)
    assert math.isclose(ends.z_score(point(1.0, 0.6, 1.4), point(1.25, 0.95, 1.55), "M_G"), -0.5)


def test_equal_values_without_spread_agree_and_unequal_ones_do_not():
    ends = load("mass_ratio_ends")
    assert ends.z_score(point(1.0, 1.0, 1.0), point(1.0, 1.0, 1.0), "M_G") == 0.0
    assert ends.z_score(point(1.0, 1.0, 1.0), point(0.5, 0.5, 0.5), "M_G") == math.inf
    assert math.isnan(ends.z_score({"M_G": float("nan")}, point(1.0, 0.9, 1.1), "M_G"))


def test_a_bias_shows_in_the_mean_z_and_the_share_within_one():
    ends = load("mass_ratio_ends")
    ref = {("c", v): point(1.0, 0.9, 1.1) for v in range(10)}
    same = {("c", v): point(1.0 + (0.01 if v % 2 else -0.01), 0.9, 1.1) for v in range(10)}
    shifted = {("c", v): point(1.3, 1.2, 1.4) for v in range(10)}
    rows, s = ends.compare(same, ref, ["M_G"])
    assert len(rows) == 10 and s["M_G"]["within_1"] == 10 and abs(s["M_G"]["mean_z"]) < 1e-9
    rows, s = ends.compare(shifted, ref, ["M_G"])
    assert s["M_G"]["within_1"] == 0 and s["M_G"]["mean_z"] > 2
    # only the keys on both sides are compared
    rows, _ = ends.compare({("c", 0): point(1, 1, 1), ("d", 0): point(1, 1, 1)}, {("c", 0): point(1, 1, 1)}, ["M_G"])
    assert [k for k, _ in rows] == [("c", 0)]


def test_json_gets_no_nan():
    ends = load("mass_ratio_ends")
    assert ends.finite_or_none({"a": [1.0, float("nan")], "b": float("inf")}) == {"a": [1.0, None], "b": None}


def synthetic_points(depends_on):
    """Two ratio slices whose outcome is a function of one normalised energy only."""
    pts = []
    for r in (0.25, 1.0):
        for k in range(8):
            x_mu = 0.5 * 2.0 ** k
            x_n = x_mu * r / (1 + r) ** 2
            x = x_mu if depends_on == "mu" else x_n
            q = math.log(x)
            pts.append({"class": "c", "mass_ratio": r, "E_over_Nmu_Ebr": x_mu, "E_over_N_Ebr": x_n,
                        "M_r": q, "interval": {"M_r": [q - 0.1, q + 0.1]}})
    return pts


def test_the_normalisation_the_outcome_depends_on_collapses_the_slices():
    sm = load("mass_ratio_smoothness")
    for depends_on, good, bad in (("mu", "E/(N_mu E_br)", "E/(N E_br)"), ("n", "E/(N E_br)", "E/(N_mu E_br)")):
        res = sm.smoothness(synthetic_points(depends_on), quantities=["M_r"])["M_r"]
        (cls, r1, r2, g), = res[good]
        (_, _, _, b), = res[bad]
        assert (cls, r1, r2) == ("c", 0.25, 1.0)
        assert g[0] < 1e-12 and g[1] < 1e-12, g
        # E/(N E_br) = E/(N_mu E_br) r / (1 + r)^2: 1/4 at r = 1, 0.16 at r = 1/4, so at one energy
        # of the wrong reading the slices differ by ln(0.25 / 0.16) (Q = ln x is exact under the
        # log interpolation); chi2 = that^2 / (0.1^2 + 0.1^2)
        jump = math.log(0.25 / 0.16)
        assert math.isclose(b[1], jump, rel_tol=1e-9), b
        assert math.isclose(b[0], jump ** 2 / 0.02, rel_tol=1e-9), b


def test_slices_that_do_not_overlap_are_not_compared():
    sm = load("mass_ratio_smoothness")
    c1 = [(1.0, 0.0, 0.1), (2.0, 0.0, 0.1)]
    c2 = [(3.0, 0.0, 0.1), (4.0, 0.0, 0.1)]
    assert sm.pair_chi2(c1, c2) is None
    assert math.isclose(sm.interp([1.0, 4.0], [0.0, 2.0], 2.0), 1.0)  # linear in log x


def channel_record(cls, n, rolling, kinetic, broken, b=0.0):
    impact = 2.0
    final = {"kinetic_translation": kinetic * impact * 0.75, "kinetic_rotation": kinetic * impact * 0.25}
    energy = {"impact": impact, "final": final, "dissipated_rolling": rolling * impact}
    return {"task": {"class": f"{cls}-n{n}", "b_frac": b, "id": "x"}, "E_over_N_Ebr": 3.66, "energy": energy,
            "contacts_broken": broken, "N1": n // 2, "N2": n // 2}


def test_channels_are_fractions_of_the_impact_energy_with_the_scatter_between_aggregates():
    ch = load("convergence_channels")
    recs = [channel_record("f", 100, r, 0.5, 300) for r in (0.1, 0.2, 0.3)]
    recs += [channel_record("f", 400, r, 0.2, 800) for r in (0.5, 0.5, 0.5)]
    _, points = ch.tables(ch.group(recs))
    p = points[("f", 3.66, 0.0)]
    m, s = p[100]["dissipated_rolling"]
    assert math.isclose(m, 0.2) and math.isclose(s, 0.1 / math.sqrt(3))
    assert math.isclose(p[100]["kinetic_left"][0], 0.5) and math.isclose(p[400]["broken_per_monomer"][0], 2.0)
    assert p[100]["dissipated_sliding"] == (0.0, 0.0)  # an absent channel is zero, not an error
    # rolling: 0.2 +- 0.0577 -> 0.5 +- 0: z = 0.3 / 0.0577 = +5.2
    assert math.isclose(ch.z_change(p[100]["dissipated_rolling"], p[400]["dissipated_rolling"]), 0.3 / (0.1 / math.sqrt(3)))
    assert ch.z_change((1.0, 0.0), (1.0, 0.0)) == 0.0 and ch.z_change((1.0, 0.0), (2.0, 0.0)) == math.inf


def test_a_class_not_named_by_its_n_is_refused():
    ch = load("convergence_channels")
    rec = channel_record("f", 100, 0.1, 0.5, 300)
    rec["task"]["class"] = "tpca-df2"
    try:
        ch.group([rec])
    except ValueError as e:
        assert "tpca-df2" in str(e)
    else:
        raise AssertionError("a class without -n<N> was accepted")


def test_the_rank_test_is_exact_and_two_sided():
    ends = load("mass_ratio_ends")
    # fully separated samples of 6 and 6: 2 of the C(12, 6) = 924 relabellings are as extreme
    assert math.isclose(ends.rank_test([1, 2, 3, 4, 5, 6], [7, 8, 9, 10, 11, 12]), 2 / 924)
    assert math.isclose(ends.rank_test([7, 8, 9, 10, 11, 12], [1, 2, 3, 4, 5, 6]), 2 / 924)
    assert ends.rank_test([1, 2, 3], [1, 2, 3]) == 1.0
    assert math.isnan(ends.rank_test([0, 0], [0, 0, 0])) and math.isnan(ends.rank_test([], [1.0]))
    # one rare large value among small ones on one side does not make the samples differ
    assert ends.rank_test([0, 0, 1, 1, 2, 300], [0, 1, 1, 2, 2, 1]) > 0.5
    assert ends.midranks([5, 1, 5, 2]) == [3.5, 1.0, 3.5, 2.0]


# --- scripts/compact_results.py: what the committed results files are shrunk with ---

def _record(sizes):
    return {"task": {"id": "x"}, "fragments": [{"n": n, "phi_sigma": 0.123456789, "from_projectile": 0, "com": [0, 0, 0]}
                                              for n in sizes]}


def test_compacting_keeps_the_ten_largest_and_counts_equal_small_ones(tmp_path):
    import json
    import subprocess
    import sys
    sizes = [500, 200, 100, 50, 40, 30, 20, 10, 9, 8, 1, 1, 1, 2]
    path = tmp_path / "r.jsonl"
    path.write_text(json.dumps(_record(sizes)) + "\n\n")
    script = os.path.join(SOURCE, "scripts", "compact_results.py")
    subprocess.run([sys.executable, script, str(path)], check=True)
    (rec,) = [json.loads(l) for l in path.read_text().splitlines() if l.strip()]
    frags = rec["fragments"]
    assert [f["n"] for f in frags[:10]] == sizes[:10] and all("com" in f for f in frags[:10])
    rest = {(f["n"], f.get("count", 1)) for f in frags[10:]}
    assert rest == {(1, 3), (2, 1)} and all("com" not in f for f in frags[10:])
    assert sum(f["n"] * f.get("count", 1) for f in frags) == sum(sizes)  # no mass lost
    assert "compacted" in rec
    before = path.read_text()
    subprocess.run([sys.executable, script, str(path)], check=True)
    assert path.read_text() == before  # compacting twice changes nothing


def test_compacting_a_missing_or_malformed_file_names_it_and_leaves_it(tmp_path):
    import subprocess
    import sys
    script = os.path.join(SOURCE, "scripts", "compact_results.py")
    missing = subprocess.run([sys.executable, script, str(tmp_path / "nope.jsonl")], capture_output=True, text=True)
    assert missing.returncode != 0 and "no such results file" in missing.stderr and "Traceback" not in missing.stderr
    bad = tmp_path / "bad.jsonl"
    bad.write_text("{not json\n")
    r = subprocess.run([sys.executable, script, str(bad)], capture_output=True, text=True)
    assert r.returncode != 0 and "not a JSON-lines results file" in r.stderr and "Traceback" not in r.stderr
    assert bad.read_text() == "{not json\n" and not (tmp_path / "bad.jsonl.tmp").exists()
