#!/usr/bin/env bash
# qavatar bench graph [STEPS]: environment steps per second of the launched node graph (sim,
# policy node, learner, evaluation sim: config/launch/transfer_door_ur5e.launch.yaml) against
# `qavatar transfer` in-process with the same settings (config/transfer_door_ur5e_cpu.yaml),
# one after the other in this run, STEPS steps each (default 3000: QAvatar with the shipped
# Door source, cpu profile). The rate is STEPS over progress.csv's time/time_elapsed at the last
# row (training time, without the start-up both share). Run from the workspace root; then
# `qavatar bench policy_roundtrip` for the observation -> action latency.
set -euo pipefail
steps=${1:-3000}
case "$steps" in ''|*[!0-9]*) echo "usage: qavatar bench graph [STEPS]" >&2; exit 2 ;; esac
for f in config/transfer_door_ur5e_cpu.yaml config/launch/transfer_door_ur5e.launch.yaml \
         src/qavatar_bringup/sources/door_panda/manifest.yaml; do
  [ -f "$f" ] || { echo "qavatar bench graph: $f not found: run from the workspace root" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-57}

elapsed() {  # time/time_elapsed of the last progress.csv row
  tail -n 1 "$1/progress.csv" | cut -d, -f2
}

qavatar transfer --config config/transfer_door_ur5e_cpu.yaml \
  --source src/qavatar_bringup/sources/door_panda --steps "$steps" --out "$tmp/in_process" \
  > "$tmp/in_process.log" 2>&1
qavatar launch config/launch/transfer_door_ur5e.launch.yaml steps:="$steps" out:="$tmp/graph" \
  > "$tmp/graph.log" 2>&1
blas=$(grep -m1 -o 'blas: [a-z]*' "$tmp/in_process.log" | cut -d' ' -f2 || true)
kernel=${OPENBLAS_CORETYPE:-auto}
awk -v n="$steps" -v a="$(elapsed "$tmp/in_process")" -v b="$(elapsed "$tmp/graph")" \
    -v blas="$blas" -v kernel="$kernel" 'BEGIN {
  printf "{\"bench\":\"graph\",\"metric\":\"env_steps_per_s_graph\",\"value\":%.4g,", n / b;
  printf "\"baseline\":\"in_process_transfer\",\"baseline_value\":%.4g,\"ratio\":%.4g,", n / a, a / b;
  printf "\"steps\":%d,\"blas\":\"%s\",\"openblas_coretype\":\"%s\"}\n", n, blas, kernel;
}'
