# Sourced by the bench scripts: says on stderr when the binary they time is a portable build.
# The figures in docs/performance-engine.md are from -DSAND_NATIVE=ON builds.
# Usage: native_note BINARY
native_note() {
  local cache
  cache="$(dirname "$1")/CMakeCache.txt"
  if [[ -f "$cache" ]] && ! grep -q '^SAND_NATIVE:BOOL=ON' "$cache"; then
    echo "note: $1 is a portable build (SAND_NATIVE off): configure with -DSAND_NATIVE=ON for figures comparable with docs/performance-engine.md (the engine was 2.2x faster so)" >&2
  fi
}
