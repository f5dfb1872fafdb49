#!/usr/bin/env bash
# The launcher links neither LibTorch nor Fast DDS: it must start fast and run where the nodes run.
#   test_launch_links_light.sh LAUNCH_EXECUTABLE
set -euo pipefail
needed=$(readelf -d "$1" | grep NEEDED)
grep -q yaml-cpp <<< "$needed" || { echo "FAIL: readelf shows no yaml-cpp in $1:"; echo "$needed"; exit 1; }
if grep -E "libtorch|libc10|fastrtps|fastcdr" <<< "$needed"; then
  echo "FAIL: $1 links the libraries above"; exit 1
fi
echo "PASS: $1 links only: $(awk -F'[][]' '{print $2}' <<< "$needed" | tr '\n' ' ')"
