#!/bin/bash
# Installs the already-built Python package into a fresh venv (with Debian's site packages, for
# numpy) by `cmake --install BUILD --component python --prefix VENV`, then imports it from
# outside the source tree and runs a tiny collision and a recipe evaluation. (pip_install.sh does
# the same through `pip install .`.)
# Usage: venv_install.sh PYTHON CMAKE BUILD
set -euo pipefail
PY=$1
CMAKE=$2
BUILD=$3
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$PY" -m venv --system-site-packages --without-pip "$DIR/venv"
"$CMAKE" --install "$BUILD" --component python --prefix "$DIR/venv" > "$DIR/install.log"
cd "$DIR"
env -u PYTHONPATH -u SAND_RECIPE_TABLES "$DIR/venv/bin/python" - "$DIR/venv" <<'PYEOF'
import os, sys
venv = os.path.realpath(sys.argv[1])
before = dict(os.environ)
import numpy as np
import sand, sand_recipe
assert dict(os.environ) == before, "import sand changed the environment"
for m in (sand, sand_recipe):
    assert os.path.realpath(m.__file__).startswith(venv), (m.__name__, m.__file__)
# the recipe reads the tables installed with the package, not the source tree's
r = sand.recipe.Recipe()
assert os.path.realpath(r.tables_dir).startswith(venv) and os.path.exists(os.path.join(r.tables_dir, "global_q.csv"))
# ... with the tables over the mass ratio (mass-ratio/), whose branch (3) the default rule takes first
assert os.path.exists(os.path.join(r.tables_dir, "mass-ratio", "M_G.csv"))
assert int(sand_recipe.Recipe().evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)["branch"].ravel()[0]) == 3
assert r.evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)["branch"] == 3
assert sand.recipe.Recipe(branch="seed").evaluate(1000 * r.m0, 1000 * r.m0, 0.155, 0.155, 200.0)["branch"] == 2
a = sand.generate("pca", 8, seed=1)
rec = sand.collide(a, sand.generate("pca", 8, seed=2), v="0.1m/s", seed=3)
n = sum(f["n"] for f in rec["fragments"])
assert n == 16 == rec["positions"].shape[0], n
assert np.bincount(rec["fragment"]).tolist() == [f["n"] for f in rec["fragments"]]
print("venv import OK:", sand.__file__, rec["classification"])
PYEOF
echo PASS
