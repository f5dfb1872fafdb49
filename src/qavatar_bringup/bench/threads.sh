#!/usr/bin/env bash
# qavatar bench threads [STEPS] [METHODS]: training steps per second of one Door/UR5e run with
# --threads 1 and with --threads 2, and of two 1-thread runs side by side (seeds 0 and 1),
# for each method (default "sac cpu paper": SAC from scratch, QAvatar `cpu` and `paper`
# profiles with the shipped Door source). The rate is over progress.csv rows STEPS/2 to STEPS
# (default 4000: rows at 2000 and 4000, so it includes the evaluation started at 2000 and
# leaves out start-up and warm-up). One JSON object per method and layout; run from the
# workspace root, on an idle machine.
set -euo pipefail
steps=${1:-4000}
methods=${2:-sac cpu paper}
case "$steps" in ''|*[!0-9]*) echo "usage: qavatar bench threads [STEPS] [METHODS]" >&2; exit 2 ;; esac
half=$((steps / 2))
for f in config/sac.yaml config/train_door_ur5e.yaml config/transfer_door_ur5e_cpu.yaml \
         config/transfer_door_ur5e.yaml src/qavatar_bringup/sources/door_panda/manifest.yaml; do
  [ -f "$f" ] || { echo "qavatar bench threads: $f not found: run from the workspace root" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run() {  # run METHOD THREADS SEED OUT
  local common=(--config config/sac.yaml --steps "$steps" --seed "$3" --threads "$2" --out "$4"
                -p train.log_interval:="$half" -p train.eval_interval:="$half")
  case "$1" in
    sac) qavatar train "${common[@]}" --config config/train_door_ur5e.yaml ;;
    cpu) qavatar transfer "${common[@]}" --config config/transfer_door_ur5e_cpu.yaml \
           --source src/qavatar_bringup/sources/door_panda ;;
    paper) qavatar transfer "${common[@]}" --config config/transfer_door_ur5e.yaml \
             --source src/qavatar_bringup/sources/door_panda ;;
    *) echo "qavatar bench threads: unknown method '$1' (sac, cpu, paper)" >&2; exit 2 ;;
  esac > "$4.log" 2>&1
}

rate() {  # steps per second between the rows at STEPS/2 and STEPS
  awk -F, -v a="$half" -v b="$steps" '$1 == a { t0 = $2 } $1 == b { t1 = $2 }
    END { if (t1 > t0) printf "%.4g", (b - a) / (t1 - t0); else print "null" }' "$1/progress.csv"
}

blas=""
for m in $methods; do
  run "$m" 1 0 "$tmp/$m-1t"
  run "$m" 2 0 "$tmp/$m-2t"
  run "$m" 1 0 "$tmp/$m-pair-a" & a=$!
  run "$m" 1 1 "$tmp/$m-pair-b" & b=$!
  wait $a $b
  [ -n "$blas" ] || blas=$(grep -m1 -o 'blas: [a-z]*' "$tmp/$m-1t.log" | cut -d' ' -f2 || true)
  one=$(rate "$tmp/$m-1t"); two=$(rate "$tmp/$m-2t")
  pa=$(rate "$tmp/$m-pair-a"); pb=$(rate "$tmp/$m-pair-b")
  awk -v m="$m" -v one="$one" -v two="$two" -v pa="$pa" -v pb="$pb" -v n="$steps" \
      -v blas="$blas" -v kernel="${OPENBLAS_CORETYPE:-auto}" 'BEGIN {
    printf "{\"bench\":\"threads\",\"method\":\"%s\",\"steps_per_s_1_thread\":%s,", m, one;
    printf "\"steps_per_s_2_threads\":%s,\"speedup_2_threads\":%.3g,", two, two / one;
    printf "\"steps_per_s_two_1_thread_runs\":[%s,%s],\"two_runs_total\":%.4g,", pa, pb, pa + pb;
    printf "\"window\":[%d,%d],\"blas\":\"%s\",\"openblas_coretype\":\"%s\"}\n", n / 2, n, blas, kernel;
  }'
done
