#!/bin/bash
# scripts/demo builds the program alone, not the tests and benchmarks (on a fresh clone those
# made the demo take minutes for a 6 s collision). Runs the script in a copy of scripts/ with
# stand-ins for install-deps, cmake and build/sand, and checks what it asked cmake to build.
# Usage: demo_script.sh SOURCE_DIR
set -euo pipefail
SRC=$1
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
mkdir -p "$DIR/tree/scripts" "$DIR/bin"
cp "$SRC/scripts/demo" "$SRC/scripts/build" "$DIR/tree/scripts/"
printf '#!/bin/sh\nexit 0\n' > "$DIR/tree/scripts/install-deps"
cat > "$DIR/bin/cmake" <<'SH'
#!/bin/sh
echo "cmake $*" >> "$CMAKE_LOG"
mkdir -p build && printf '#!/bin/sh\necho "sand $*" >> "$CMAKE_LOG"\n' > build/sand && chmod +x build/sand
SH
chmod +x "$DIR/tree/scripts/demo" "$DIR/tree/scripts/install-deps" "$DIR/bin/cmake"
export CMAKE_LOG="$DIR/log"
PATH="$DIR/bin:$PATH" "$DIR/tree/scripts/demo" > /dev/null
grep -q -- "--build build.* --target sand\b" "$DIR/log" || { echo "FAIL: scripts/demo does not build --target sand alone:"; cat "$DIR/log"; exit 1; }
if grep -- "--build" "$DIR/log" | grep -qv -- "--target sand"; then
  echo "FAIL: scripts/demo builds more than the program:"; cat "$DIR/log"; exit 1
fi
grep -q "^sand demo -o demo" "$DIR/log" || { echo "FAIL: the demo did not run"; cat "$DIR/log"; exit 1; }
echo PASS
