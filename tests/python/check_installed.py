"""Checks a `sand` installed into a venv by pip, run with the venv's python from outside the
source tree (tests/python/pip_install.sh, scripts/check-pip-install).
Usage: VENV/bin/python check_installed.py VENV VERSION"""
import importlib.metadata, os, sys
venv, version = os.path.realpath(sys.argv[1]), sys.argv[2]
before = dict(os.environ)
import numpy as np
import sand, sand_recipe
assert dict(os.environ) == before, "import sand changed the environment: " + repr(
    {k: v for k, v in os.environ.items() if before.get(k) != v})
for m in (sand, sand_recipe, sand._sand):
    assert os.path.realpath(m.__file__).startswith(venv), (m.__name__, m.__file__)
pkg = os.path.dirname(sand.__file__)
for f in ("py.typed", "_sand.pyi"):
    assert os.path.isfile(os.path.join(pkg, f)), f
assert importlib.metadata.version("sand") == version, (importlib.metadata.version("sand"), version)
files = [str(f) for f in importlib.metadata.files("sand")]
assert "sand/data/recipe/global_q.csv" in files and "sand/_sand.pyi" in files, files[:20]
assert "sand/data/recipe/mass-ratio/M_G.csv" in files, "the tables over the mass ratio are not in the package"
# the recipe reads the tables installed with the package, by every way of asking for them
r = sand.recipe.Recipe()
assert os.path.realpath(r.tables_dir).startswith(venv), r.tables_dir
# (the default rule takes the installed tables over the mass ratio first: branch 3)
assert r.evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)["branch"] == 3
assert sand.recipe.Recipe(tables="sand-classes").tables_dir.startswith(r.tables_dir)
for compiled in (sand._sand.recipe.Recipe(), sand_recipe.Recipe()):
    assert int(compiled.evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)["branch"].ravel()[0]) == 3
a = sand.generate("pca", 8, seed=1)
rec = sand.collide(a, sand.generate("pca", 8, seed=2), v="0.1m/s", seed=3)
n = sum(f["n"] for f in rec["fragments"])
assert n == 16 == rec["positions"].shape[0], n
assert np.bincount(rec["fragment"]).tolist() == [f["n"] for f in rec["fragments"]]
assert sand.measure(a)["n"] == 8
print("pip install OK:", sand.__file__, rec["classification"])
