#!/usr/bin/env bash
# Configures, builds and runs an outside CMake project against the installed workspace:
#   check_consumer.sh SOURCE_DIR BUILD_DIR [extra cmake args, e.g. -DCMAKE_DISABLE_FIND_PACKAGE_Torch=ON]
# Fails when configuring, building or running fails, or when the built program links a
# shared library the boundary forbids (FORBIDDEN_LIBS in SOURCE_DIR/forbidden.txt).
set -euo pipefail
src=$1 build=$2
shift 2
rm -rf "$build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" > "$build.configure.log" 2>&1 || {
  cat "$build.configure.log"; echo "FAIL: configuring $src with $*"; exit 1; }
cmake --build "$build" -j 2 > "$build.build.log" 2>&1 || { tail -n 40 "$build.build.log"; echo "FAIL: building $src"; exit 1; }
"$build/consumer"
if [ -f "$src/forbidden.txt" ]; then
  needed=$(readelf -d "$build/consumer" | grep NEEDED || true)
  while read -r lib; do
    [ -n "$lib" ] || continue
    if echo "$needed" | grep -q "$lib"; then
      echo "FAIL: $src links $lib:"; echo "$needed"; exit 1
    fi
  done < "$src/forbidden.txt"
fi
echo "PASS: $(basename "$src") configured, linked and ran with $*"
