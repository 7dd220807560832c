#!/usr/bin/env bash
# The sand.dustpy tests that need DustPy itself (tests/python/test_dustpy_sim.py), with an
# interpreter that can import dustpy: $SAND_DUSTPY_PYTHON, else /work/venv-dustpy/bin/python,
# else the one given as $1. Where none can, says why and exits 77 (ctest reports SKIPPED).
set -u
here=$(cd "$(dirname "$0")" && pwd)
fallback=${1:-python3}
for py in "${SAND_DUSTPY_PYTHON:-}" /work/venv-dustpy/bin/python "$fallback"; do
  [ -n "$py" ] || continue
  if "$py" -c "import dustpy" >/dev/null 2>&1; then
    echo "dustpy tests with $py (dustpy $("$py" -c 'import dustpy; print(dustpy.__version__)'))"
    exec "$py" -m pytest -q -rs -p no:cacheprovider "$here/test_dustpy_sim.py"
  fi
done
echo "SKIPPED: dustpy is not importable (tried \$SAND_DUSTPY_PYTHON, /work/venv-dustpy/bin/python, $fallback);"
echo "         pip install dustpy, or set SAND_DUSTPY_PYTHON to an interpreter that has it"
exit 77
