#!/bin/bash
# A build without MPI, pybind11 or HDF5 (hidden from CMake with CMAKE_DISABLE_FIND_PACKAGE_*)
# still registers the tests that need them, and ctest reports each as skipped with the reason
# (they were left out, and ctest went green without them).
# Usage: missing_deps.sh SOURCE_DIR CMAKE CTEST
set -euo pipefail
SRC=$1
CMAKE=$2
CTEST=$3
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$CMAKE" -S "$SRC" -B "$DIR" -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON -DSAND_ENABLE_BENCHMARKS=OFF > "$DIR/configure.log" 2>&1 ||
  { cat "$DIR/configure.log"; echo "FAIL: configure"; exit 1; }
rc=0
"$CTEST" --test-dir "$DIR" -R '^(study\.mpi_sweep|python\.pytest|python\.hdf5|recipe\.pytest)$' -V > "$DIR/ctest.log" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { cat "$DIR/ctest.log"; echo "FAIL: ctest exit $rc"; exit 1; }
for t in study.mpi_sweep python.pytest python.hdf5 recipe.pytest; do
  grep -Eq "$t .*Skipped" "$DIR/ctest.log" || { cat "$DIR/ctest.log"; echo "FAIL: $t not reported as skipped"; exit 1; }
done
grep -q "skipped: MPI not found at configure time" "$DIR/ctest.log" || { cat "$DIR/ctest.log"; echo "FAIL: no MPI reason"; exit 1; }
grep -q "skipped: pybind11 or Python3 development files missing" "$DIR/ctest.log" || { echo "FAIL: no Python reason"; exit 1; }
# HDF5 alone missing: the Python tests run, python.hdf5 is skipped with HDF5's reason.
"$CMAKE" -S "$SRC" -B "$DIR/h" -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON -DSAND_ENABLE_BENCHMARKS=OFF > "$DIR/configure.log" 2>&1 ||
  { cat "$DIR/configure.log"; echo "FAIL: configure without HDF5"; exit 1; }
"$CTEST" --test-dir "$DIR/h" -R '^python\.hdf5$' -V > "$DIR/ctest.log" 2>&1 || true
grep -Eq "python.hdf5 .*Skipped" "$DIR/ctest.log" && grep -q "skipped: HDF5 not found at configure time" "$DIR/ctest.log" ||
  { cat "$DIR/ctest.log"; echo "FAIL: python.hdf5 without HDF5 not skipped with its reason"; exit 1; }
echo PASS
