#!/bin/bash
# `pip install --no-build-isolation .` into a fresh venv through the build backend of
# pyproject.toml, offline (--no-index: numpy comes from Debian's site packages), with the
# backend told to package the already-built module of BUILD (reuse-build: no configure, no
# compile, so the test takes seconds; scripts/check-pip-install does the whole build from a fresh
# clone). Then, from outside the source tree: the package and its stubs come from the venv, the
# recipe reads the tables installed with it, `import sand` leaves the environment alone, the
# installed metadata carries CMake's version, and a tiny collision runs.
# Usage: pip_install.sh PYTHON SOURCE BUILD
set -euo pipefail
PY=$1
SRC=$2
BUILD=$3
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$PY" -m venv --system-site-packages "$DIR/venv"
cd "$DIR"
env -u PYTHONPATH PIP_DISABLE_PIP_VERSION_CHECK=1 "$DIR/venv/bin/pip" install --no-build-isolation --no-index \
  --config-settings "reuse-build=$BUILD" "$SRC" > "$DIR/pip.log" 2>&1 || { cat "$DIR/pip.log"; exit 1; }
version=$(sed -n 's/^project(sand VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
cd "$DIR" && env -u PYTHONPATH -u SAND_RECIPE_TABLES "$DIR/venv/bin/python" "$SRC/tests/python/check_installed.py" \
  "$DIR/venv" "$version"
echo PASS
