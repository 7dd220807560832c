#!/bin/bash
# cmake --install gives a package that a project outside the tree links (ARCHITECTURE.md: a
# coagulation code can link the recipe alone). Installs this build into a temporary prefix
# (copies only, no rebuild), copies examples/link-recipe out of the tree, configures it with
# the recipe component alone and builds it, checks that no engine library is on its link line,
# runs it, and checks its value against the installed program's `sand recipe --json` on the
# installed tables, to the bit.
# Usage: install_example.sh SOURCE_DIR BINARY_DIR CMAKE
set -euo pipefail
SRC=$1
BIN=$2
CMAKE=$3
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
P=$DIR/prefix
fail() { echo "FAIL: $*"; exit 1; }

"$CMAKE" --install "$BIN" --prefix "$P" > "$DIR/install.log" 2>&1 || { cat "$DIR/install.log"; fail "cmake --install"; }
for f in bin/sand include/sand/recipe/recipe.hpp include/sand/physics/system.hpp include/sand/core/version.hpp \
         share/sand/recipe/global_q.csv share/sand/recipe/sand-n1000/global_q.csv share/sand/recipe/mass-ratio/M_G.csv; do
  [[ -e $P/$f ]] || fail "$f not installed"
done
[[ ! -e $P/include/sand/cli ]] || fail "the program's own headers (cli/) were installed"
for stage in core physics aggregate render collision study recipe; do
  compgen -G "$P/lib*/libsand_$stage.a" > /dev/null || fail "libsand_$stage.a not installed"
  compgen -G "$P/lib*/cmake/sand/sand-$stage-targets.cmake" > /dev/null || fail "sand-$stage-targets.cmake not installed"
done

cp -r "$SRC/examples/link-recipe" "$DIR/example"
"$CMAKE" -S "$DIR/example" -B "$DIR/build" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release > "$DIR/configure.log" 2>&1 \
  || { cat "$DIR/configure.log"; fail "configuring the example against the installed package"; }
"$CMAKE" --build "$DIR/build" > "$DIR/build.log" 2>&1 || { cat "$DIR/build.log"; fail "building the example"; }
link=$(cat "$DIR/build/CMakeFiles/link_recipe.dir/link.txt")
[[ $link == *libsand_recipe.a* ]] || fail "the example does not link libsand_recipe.a: $link"
for stage in physics aggregate render collision study; do
  [[ $link != *libsand_$stage.a* ]] || fail "the recipe alone pulled in libsand_$stage.a: $link"
done

out=$("$DIR/build/link_recipe") || fail "link_recipe exited with $?"
echo "$out"
"$DIR/build/link_recipe" "$DIR/no-such-dir" > /dev/null 2>&1 && fail "link_recipe accepted a missing table directory"
m=$(sed -n 's/^m //p' <<< "$out")
ref=$("$P/bin/sand" recipe --m1 "${m}g" --m2 "${m}g" --phi1 0.17 --phi2 0.17 --v 150 --tables "$P/share/sand/recipe" --json) \
  || fail "the installed sand recipe failed"
/usr/bin/python3 - "$out" "$ref" <<'PY' || fail "the example's value differs from sand recipe's"
import json, sys
got = dict(line.split(" ", 1) for line in sys.argv[1].splitlines())
ref = json.loads(sys.argv[2])
ok = (got["branch"] == ref["branch"] == "mass-ratio" and got["in_domain"] == "1" and ref["in_domain"]
      and float(got["q"]) == ref["q"] and -1 < ref["q"] < 0)
print(f"example: {got['branch']} q = {got['q']}; sand recipe: {ref['branch']} q = {ref['q']!r}")
sys.exit(0 if ok else 1)
PY
echo PASS
