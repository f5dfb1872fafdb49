#!/usr/bin/env bash
# qavatar bench graph [STEPS]: environment steps per second of the launched node graph (sim,
# policy node, learner, evaluation sim: config/launch/transfer_door_ur5e.launch.yaml) against
# `qavatar transfer` in-process with the same settings (config/transfer_door_ur5e_cpu.yaml),
# one after the other in this run, STEPS steps each (default 4000: QAvatar with the shipped
# Door source, cpu profile). The rate is the last progress.csv row's steps over its
# time/time_elapsed (training and evaluation time, without the start-up both share). Run from the workspace root; then
# `qavatar bench policy_roundtrip` for the observation -> action latency.
set -euo pipefail
steps=${1:-4000}
case "$steps" in ''|*[!0-9]*) echo "usage: qavatar bench graph [STEPS]" >&2; exit 2 ;; esac
for f in config/transfer_door_ur5e_cpu.yaml config/launch/transfer_door_ur5e.launch.yaml \
         src/qavatar_bringup/sources/door_panda/manifest.yaml; do
  [ -f "$f" ] || { echo "qavatar bench graph: $f not found: run from the workspace root" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-57}

rate() {  # steps per second at the last progress.csv row
  tail -n 1 "$1/progress.csv" | awk -F, '{ printf "%.6g", $1 / $2 }'
}

qavatar transfer --config config/transfer_door_ur5e_cpu.yaml \
  --source src/qavatar_bringup/sources/door_panda --steps "$steps" --out "$tmp/in_process" \
  > "$tmp/in_process.log" 2>&1
qavatar launch config/launch/transfer_door_ur5e.launch.yaml steps:="$steps" out:="$tmp/graph" \
  > "$tmp/graph.log" 2>&1
blas=$(grep -m1 -o 'blas: [a-z]*' "$tmp/in_process.log" | cut -d' ' -f2 || true)
kernel=${OPENBLAS_CORETYPE:-auto}
load=$(cut -d' ' -f1 /proc/loadavg)
awk -v n="$steps" -v a="$(rate "$tmp/in_process")" -v b="$(rate "$tmp/graph")" \
    -v blas="$blas" -v kernel="$kernel" -v load="$load" 'BEGIN {
  printf "{\"bench\":\"graph\",\"metric\":\"env_steps_per_s_graph\",\"value\":%.4g,", b;
  printf "\"baseline\":\"in_process_transfer\",\"baseline_value\":%.4g,\"ratio\":%.4g,", a, b / a;
  printf "\"loadavg_1min_after\":%s,", load;
  printf "\"steps\":%d,\"blas\":\"%s\",\"openblas_coretype\":\"%s\"}\n", n, blas, kernel;
}'
