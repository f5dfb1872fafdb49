#!/usr/bin/env bash
# qavatar_sim itself (library and sim_node) needs no LibTorch: the package configures with
# LibTorch made unfindable, and the installed sim_node links neither LibTorch nor c10.
#   check_sim_package.sh SIM_SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
rm -rf "$build"
cmake -S "$src" -B "$build" -DCMAKE_DISABLE_FIND_PACKAGE_Torch=ON -DBUILD_TESTING=OFF > "$build.log" 2>&1 || {
  cat "$build.log"; echo "FAIL: qavatar_sim does not configure without LibTorch"; exit 1; }
node=""
IFS=: read -ra prefixes <<< "${CMAKE_PREFIX_PATH:-}"
for p in "${prefixes[@]}"; do
  [ -x "$p/lib/qavatar_sim/sim_node" ] && { node="$p/lib/qavatar_sim/sim_node"; break; }
done
[ -n "$node" ] || { echo "FAIL: no installed lib/qavatar_sim/sim_node on CMAKE_PREFIX_PATH"; exit 1; }
if readelf -d "$node" | grep NEEDED | grep -E "libtorch|libc10"; then
  echo "FAIL: $node links LibTorch"; exit 1
fi
echo "PASS: qavatar_sim configures without LibTorch and $node links none"
