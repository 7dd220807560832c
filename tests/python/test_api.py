"""The package's interface as the command line's (issue 27): one exception hierarchy, the CLI's key
names and defaults, sweep failures that cannot be missed, an import that leaves the environment
alone, and recipe tables, validations and pictures from Python, each against the command.
(ctest python.pytest; or PYTHONPATH=build/python SAND_BINARY=build/sand /usr/bin/python3 -m pytest
tests/python/test_api.py)"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import sand

SOURCE = os.environ.get("SAND_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SAND = os.environ.get("SAND_BINARY", "")
TINY = os.path.join(SOURCE, "data", "studies", "tiny.toml")


def need_cli():
    if not SAND or not os.path.exists(SAND):
        pytest.skip("sand binary not given (SAND_BINARY)")


def cli(*args, check=True):
    return subprocess.run([SAND, *args], capture_output=True, text=True, check=check)


# --- one exception hierarchy ---------------------------------------------------------------------

GOOD = sand.generate("pca", 5, seed=1)


@pytest.mark.parametrize("call", [
    # checks of the package's Python
    lambda: sand.generate("pca", 0),
    lambda: sand.generate("pca", 5, seed=-1),
    lambda: sand.generate(5, 5),
    lambda: sand.quantity("3 parsecs", "length"),
    lambda: sand.quantity(object(), "length"),
    lambda: sand.collide(GOOD, GOOD, v=-1.0),
    lambda: sand.collide(GOOD, GOOD, model=3),
    lambda: sand.measure(GOOD, area=5),
    lambda: sand.Aggregate(np.zeros((3, 3)), radius=-1.0),
    # checks of the compiled module (the conversions of convert.cpp)
    lambda: sand.Aggregate(np.zeros((4, 2))),
    lambda: sand.Aggregate([["a", "b", "c"]]),
    lambda: sand.measure(np.zeros((0, 3)), radius=1e-4),
    lambda: sand.collide(np.array([[0, 0, 0], [np.nan, 0, 0]]), GOOD),
    lambda: sand.to_ase(np.zeros(3), radius=1e-4),
    # the library's, through the bindings
    lambda: sand.generate("nope", 10),
    lambda: sand.collide(GOOD, np.zeros((2, 3))),
    lambda: sand.Material.by_name("marble"),
    lambda: sand.parse_contact_model("hertz"),
    lambda: sand.recipe.Recipe().evaluate(-1.0, 1e-9, 0.1, 0.1, 100.0),
    lambda: sand.recipe.Recipe(branch="global"),
    lambda: sand.recipe.Recipe(tables="no-such-set"),
    lambda: sand.recipe.log_grid_edges([1.0]),
    lambda: sand._sand.recipe.Recipe().kernel(np.zeros((2, 2)), 0.1, 1.0),
    lambda: sand.validate("nope"),
    lambda: sand.validate("jkr", model="jkr", break_cost=0.5),
    lambda: sand.render(GOOD, "x.png", size=3),
    lambda: sand.dustpy.log_grid_edges([1.0]),
    # missing files: MissingFileError, a sand.Error too
    lambda: sand.read_xyz("/nonexistent/a.xyz"),
    lambda: sand.sweep("/nonexistent/s.toml"),
])
def test_every_error_is_a_sand_error(call):
    import sand.dustpy  # noqa: F401 (its errors too)
    with pytest.raises(sand.Error) as e:
        call()
    assert isinstance(e.value, ValueError)  # what callers caught before still catches it
    assert str(e.value) and "\n" not in str(e.value).strip(), str(e.value)


def test_the_hierarchy():
    assert issubclass(sand.MissingFileError, sand.Error) and issubclass(sand.MissingFileError, FileNotFoundError)
    assert issubclass(sand.SweepError, sand.Error) and issubclass(sand.Error, ValueError)
    assert sand.recipe.RecipeError is sand.Error and sand._sand.Error is sand.Error


# --- the command line's key names -----------------------------------------------------------------

def test_measure_keys_are_the_cli_keys(tmp_path):
    need_cli()
    a = sand.generate("tpca", 30, seed=2)
    p = tmp_path / "a.xyz"
    sand.write_xyz(p, a)
    m = sand.measure(a)
    j = json.loads(cli("measure", str(p), "--json").stdout)
    # every key is one of the command's, with its value ('units' is worded for each)
    assert set(m) - set(j) == set(), set(m) - set(j)
    assert {"n", "r_sigma", "r_out", "r_g", "phi_sigma", "sigma", "coordination"} <= set(m)
    for k in set(m) - {"units"}:
        assert m[k] == pytest.approx(j[k], rel=1e-12), k
    for old, new in (("N", "n"), ("R_sigma", "r_sigma"), ("R_out", "r_out"), ("R_g", "r_g")):
        with pytest.raises(KeyError, match=new):
            m[old]
    assert sand.measure(p)["n"] == 30  # a file, as the command takes


def test_model_energies_keys_are_the_records():
    rec = sand.collide("pca:n=3,seed=1", "pca:n=3,seed=2", v=20.0, model="first-contact", arrays=False)
    e = sand.model_energies("first-contact")
    block = {k: v for k, v in rec["model"].items() if k not in ("name", "description")}
    assert e == block, (e, block)
    assert e["first_contact_energy"] > 0 and e["every_contact"] is False
    with pytest.raises(KeyError, match="first_contact_energy"):
        e["first_contact"]


# --- sweep: the command's defaults, failures that cannot be missed --------------------------------

def test_sweep_defaults_are_the_cli_defaults(tmp_path):
    out = tmp_path / "t.jsonl"
    s = sand.sweep(TINY, out, fake=0.0)
    assert s["jobs"] == os.cpu_count()  # --jobs: every core
    assert s["errors"] == str(out) + ".errors.jsonl" and s["failed"] == 0 and s["done"] == 4
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        assert sand.sweep(TINY, fake=0.0)["results"] == "tiny.jsonl"  # STUDY's stem, as the command's
    finally:
        os.chdir(cwd)


def test_sweep_failures_raise_and_say_where(tmp_path):
    study = tmp_path / "bad.toml"
    study.write_text('name = "bad"\nseed = 1\norientations = 1\nvelocities = [10.0]\nb_frac = [0.0, 0.5]\n\n'
                     '[[aggregate]]\nname = "gone"\nfile = "gone.xyz"\n')
    out = tmp_path / "bad.jsonl"
    with pytest.raises(sand.SweepError, match="2 collisions failed") as e:
        sand.sweep(study, out, jobs=1)
    stats = e.value.stats
    assert stats["failed"] == 2 and stats["done"] == 0 and stats["errors"] == str(out) + ".errors.jsonl"
    with open(stats["errors"]) as f:
        failed = [json.loads(line) for line in f]
    assert len(failed) == 2 and all("gone.xyz" in x["error"] for x in failed)
    # check=False: the counts, the failures in them
    assert sand.sweep(study, out, jobs=1, check=False)["failed"] == 2
    if SAND and os.path.exists(SAND):
        r = cli("sweep", str(study), "-o", str(tmp_path / "cli.jsonl"), "--jobs", "1", check=False)
        assert r.returncode == 1 and "2 collisions failed" in r.stderr
        assert os.path.exists(tmp_path / "cli.jsonl.errors.jsonl")


# --- import sand leaves the environment alone ------------------------------------------------------

def test_import_leaves_the_environment_alone(tmp_path):
    code = ("import os, sys, json; before = dict(os.environ); cwd = os.getcwd(); import sand, sand.recipe, "
            "sand.dustpy; r = sand.recipe.Recipe(); "
            "print(json.dumps({'changed': {k: v for k, v in os.environ.items() if before.get(k) != v}, "
            "'removed': [k for k in before if k not in os.environ], 'cwd': os.getcwd() == cwd}))")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMP_", "SAND_RECIPE"))}
    # the package of this test run, from another folder
    env["PYTHONPATH"] = os.pathsep.join([os.path.dirname(os.path.dirname(os.path.abspath(sand.__file__)))] +
                                        [os.path.abspath(p) for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r == {"changed": {}, "removed": [], "cwd": True}, r


# --- recipe tables, validations and pictures from Python ------------------------------------------

def test_analyse_writes_the_recipe_tables_the_cli_writes(tmp_path):
    need_cli()
    out = tmp_path / "t.jsonl"
    sand.sweep(TINY, out, jobs=1, fake=0.0)
    a = sand.analyse(out, tables=tmp_path / "py")
    cli("analyse", str(out), "-o", str(tmp_path / "cli"))
    theirs = tmp_path / "cli" / "tables"
    names = sorted(os.path.relpath(os.path.join(d, f), theirs) for d, _, fs in os.walk(theirs) for f in fs)
    assert names and sorted(os.path.relpath(p, tmp_path / "py") for p in a["tables"]) == names
    assert "global_q.csv" in names
    for n in names:
        assert (tmp_path / "py" / n).read_text() == (theirs / n).read_text(), n
    t = sand.recipe.read_table(tmp_path / "py" / "global_M_G.csv")
    assert t["quantity"] == "M_G" and t["values"].shape == (t["rows"].size, t["cols"].size)


def test_validate_matches_the_cli():
    need_cli()
    assert sand.validation_names() == cli("validate", "--list").stdout.split()
    mine = sand.validate("jkr")
    theirs = json.loads(cli("validate", "jkr", "--json").stdout)
    theirs = theirs if isinstance(theirs, list) else [theirs]
    assert [r["name"] for r in mine] == [r["name"] for r in theirs] and len(mine) >= 2
    for p, c in zip(mine, theirs):
        assert p["measured"] == c["measured"] and p["pass"] is c["pass"] is True
        assert p["inputs"] == c["inputs"]
    assert sand.validate(["jkr"], model="break-cost", break_cost=0.5)[0]["inputs"]["model"] != mine[0]["inputs"]["model"]


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_render_draws_what_the_cli_draws(tmp_path):
    need_cli()
    a = sand.generate("tpca", 40, seed=4)
    p = tmp_path / "a.xyz"
    sand.write_xyz(p, a)
    info = sand.render(p, tmp_path / "py.png", size=200, circles=True)
    cli("render", str(p), "-o", str(tmp_path / "cli.png"), "--size", "200", "--circles")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert info["inputs"][0]["file"] == str(p) and info["inputs"][0]["n"] == 40
    assert info["inputs"][0]["r_sigma"] == pytest.approx(sand.measure(a)["r_sigma"], rel=1e-12)
    # arrays in memory, panels, a collision's fragments as labels
    rec = sand.collide("pca:n=10,seed=1", "pca:n=10,seed=2", v="5m/s")
    out = sand.render([rec["initial_positions"], rec["positions"]], tmp_path / "panels.png", radius=6e-5, size=100,
                      labels=[None, rec["fragment"]], captions=["before", "after"], title="a collision")
    assert png_size(tmp_path / "panels.png")[0] > 200 and out["inputs"][1]["in_memory"] is True
    with pytest.raises(sand.Error, match="labels\\[1\\]: 3 labels for 20 monomers"):
        sand.render([rec["positions"]] * 2, tmp_path / "x.png", radius=6e-5, labels=[None, [0, 1, 2]])
    with pytest.raises(sand.Error, match="radius"):
        sand.render(rec["positions"], tmp_path / "x.png")
