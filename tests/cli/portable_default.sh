#!/bin/bash
# The default build is portable: no -march=native in any compile command (a binary built on a
# cluster's login node must run on its compute nodes); -DSAND_NATIVE=ON adds it, for benchmarks.
# Usage: portable_default.sh SOURCE_DIR CMAKE
set -euo pipefail
SRC=$1
CMAKE=$2
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$CMAKE" -S "$SRC" -B "$DIR/default" -DSAND_ENABLE_BENCHMARKS=OFF > "$DIR/log" 2>&1 || { cat "$DIR/log"; echo "FAIL: configure"; exit 1; }
grep -q '"command"' "$DIR/default/compile_commands.json" || { echo "FAIL: no compile commands"; exit 1; }
if grep -q -- '-march=native' "$DIR/default/compile_commands.json"; then
  echo "FAIL: the default build compiles with -march=native"; exit 1
fi
"$CMAKE" -S "$SRC" -B "$DIR/native" -DSAND_NATIVE=ON -DSAND_ENABLE_BENCHMARKS=OFF > "$DIR/log" 2>&1 || { cat "$DIR/log"; echo "FAIL: configure native"; exit 1; }
grep -q -- '-march=native' "$DIR/native/compile_commands.json" || { echo "FAIL: SAND_NATIVE=ON does not add -march=native"; exit 1; }
echo PASS
