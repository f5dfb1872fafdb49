#!/usr/bin/env bash
# qavatar bench scaling [--sims "1 2 4"] [--methods "sac qavatar_cpu qavatar_paper"]
#                       [--modes "lockstep realtime"] [--warmup S] [--window S]
# One learner fed by N sims, each sim and its policy node on a host of its own (a network
# namespace joined to the learner's by a bridge, discovery through a Fast DDS discovery server on
# the learner's host, as across real hosts: docs/node_graph.md "Across hosts"). For each method,
# mode and N: after --warmup s (default 25) of training, over --window s (default 40), the
# transitions collected (arrived at the learner) and inserted per second, gradient updates per
# second, the update-to-data ratio held (updates / transitions collected in the window: a
# realtime learner that falls behind holds less), and each process's CPU share (1.0 = a core,
# from /proc). One JSON object per configuration. Needs root (ip netns) and fastdds-tools; run
# from the workspace root with the install sourced, on an idle machine.
set -euo pipefail
sims_list="1 2 4"; methods="sac qavatar_cpu qavatar_paper"; modes="lockstep realtime"
warmup=25; window=40
usage() { echo "usage: qavatar bench scaling [--sims \"1 2 4\"] [--methods \"sac qavatar_cpu qavatar_paper\"] [--modes \"lockstep realtime\"] [--warmup S] [--window S]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --sims) sims_list=$2; shift 2 ;;
    --methods) methods=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    *) usage ;;
  esac
done
for n in $sims_list $warmup $window; do case "$n" in ''|*[!0-9]*) usage ;; esac; done
for m in $methods; do case "$m" in sac|qavatar_cpu|qavatar_paper) ;; *) echo "qavatar bench scaling: unknown method '$m' (sac, qavatar_cpu, qavatar_paper)" >&2; exit 2 ;; esac; done
for m in $modes; do case "$m" in lockstep|realtime) ;; *) echo "qavatar bench scaling: unknown mode '$m' (lockstep, realtime)" >&2; exit 2 ;; esac; done
. "$(dirname "$0")/netns.sh"
netns_require scaling
source_dir=src/qavatar_bringup/sources/door_panda
for f in config/sac.yaml config/graph_door_ur5e.yaml "$source_dir/manifest.yaml"; do
  [ -f "$f" ] || { echo "qavatar bench scaling: $f not found: run from the workspace root" >&2; exit 2; }
done
sim_node=$(netns_node qavatar_sim sim_node)
policy_node=$(netns_node qavatar_core policy_node)
learner_node=$(netns_node qavatar_core learner_node)
qavatar_cli=$(command -v qavatar)

tmp=$(mktemp -d)
trap 'netns_stop; netns_end; rm -rf "$tmp"' EXIT
max_sims=0
for n in $sims_list; do [ "$n" -gt "$max_sims" ] && max_sims=$n; done
netns_begin
netns_add_host learner
learner_addr=$host_addr
for ((i = 0; i < max_sims; i++)); do netns_add_host "arm$i"; done

export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((160 + $$ % 60))}
export ROS_DISCOVERY_SERVER="$learner_addr:11811"
ticks=$(getconf CLK_TCK)
field() { grep -m1 "^$1: " | awk '{ print $2 }'; }  # field NAME < echo output

# The learner's status now: "stamp_s env_steps received updates".
status() {
  local out
  out=$(ip netns exec "${netns_prefix}learner" "$qavatar_cli" topic echo /qavatar/status --once --wait 8 2>/dev/null)
  local sec nsec
  sec=$(echo "$out" | grep -m1 '^  sec: ' | awk '{ print $2 }')
  nsec=$(echo "$out" | grep -m1 '^  nanosec: ' | awk '{ print $2 }')
  echo "$sec.$(printf '%09d' "$nsec") $(echo "$out" | field env_steps) $(echo "$out" | field received) $(echo "$out" | field updates)"
}

measure() {  # measure METHOD MODE N
  local method=$1 mode=$2 n=$3 run="$tmp/run_$1_$2_$3"
  local -a roles=()  # of each pid in $pids
  # the server itself (`fastdds discovery` is a wrapper that runs it as a child, whose CPU
  # /proc would not show here)
  netns_exec learner fast-discovery-server -i 0 -l "$learner_addr" -p 11811 \
    > "$tmp/server.log" 2>&1 &
  pids+=($!); roles+=(server)
  local namespaces=""
  for ((i = 0; i < n; i++)); do
    namespaces+="${namespaces:+,}ur5e_$i"
    netns_exec "arm$i" "$sim_node" --params-file config/graph_door_ur5e.yaml \
      -p namespace:=ur5e_$i -p env_id:=$i -p run:="$run" -p mode:="$mode" -p seed:=$i \
      > "$tmp/sim_$i.log" 2>&1 &
    pids+=($!); roles+=(sim)
    netns_exec "arm$i" "$policy_node" --params-file config/graph_door_ur5e.yaml \
      -p namespace:=ur5e_$i -p seed:=$i > "$tmp/policy_$i.log" 2>&1 &
    pids+=($!); roles+=(policy)
  done
  local -a method_params
  case "$method" in
    sac) method_params=(-p qavatar.method:=sac) ;;
    qavatar_cpu) method_params=(-p qavatar.method:=qavatar -p qavatar.flow_profile:=cpu) ;;
    qavatar_paper) method_params=(-p qavatar.method:=qavatar -p qavatar.flow_profile:=paper) ;;
  esac
  netns_exec learner "$learner_node" --params-file config/sac.yaml \
    --params-file config/graph_door_ur5e.yaml -p "learner.namespaces:=[$namespaces]" \
    -p 'learner.eval_namespace:=""' -p learner.all_sims_wait_s:=60 -p out:="$run" \
    -p source:="$source_dir" "${method_params[@]}" -p threads:=1 \
    -p train.total_steps:=100000000 -p train.eval_interval:=0 -p train.checkpoint_interval:=0 \
    > "$tmp/learner.log" 2>&1 &
  pids+=($!); roles+=(learner)
  local waited=0
  until grep -q "sims on $n namespace" "$tmp/learner.log"; do
    sleep 1; waited=$((waited + 1))
    if [ "$waited" -gt 120 ] || ! kill -0 "${pids[-1]}" 2>/dev/null; then
      echo "qavatar bench scaling: the learner did not start ($method $mode $n):" >&2
      tail -5 "$tmp/learner.log" >&2; exit 1
    fi
  done
  sleep "$warmup"
  local -a c0=() c1=()
  for p in "${pids[@]}"; do c0+=("$(cpu_ticks "$p")"); done
  local w0; w0=$(date +%s.%N)
  local s0; s0=$(status)
  sleep "$window"
  local s1; s1=$(status)
  local w1; w1=$(date +%s.%N)
  for p in "${pids[@]}"; do c1+=("$(cpu_ticks "$p")"); done
  local shares=""
  for ((k = 0; k < ${#pids[@]}; k++)); do
    shares+="${shares:+ }${roles[$k]}=$(awk -v a="${c0[$k]}" -v b="${c1[$k]}" -v t="$ticks" -v w0="$w0" -v w1="$w1" 'BEGIN { printf "%.3f", (b - a) / t / (w1 - w0) }')"
  done
  netns_stop
  local blas; blas=$(grep -m1 -o 'blas: [a-z]*' "$tmp/learner.log" | cut -d' ' -f2 || true)
  awk -v method="$method" -v mode="$mode" -v n="$n" -v s0="$s0" -v s1="$s1" -v shares="$shares" \
      -v blas="$blas" -v kernel="${OPENBLAS_CORETYPE:-auto}" 'BEGIN {
    split(s0, a, " "); split(s1, b, " ");
    dt = b[1] - a[1];
    if (dt <= 0) { printf "qavatar bench scaling: no status over the window (%s %s %d)\n", method, mode, n > "/dev/stderr"; exit 1 }
    collected = (b[3] - a[3]) / dt; inserted = (b[2] - a[2]) / dt; updates = (b[4] - a[4]) / dt;
    utd = collected > 0 ? updates / collected : 0;
    split(shares, kv, " ");
    for (k in kv) { split(kv[k], p, "="); cpu[p[1]] += p[2] }
    printf "{\"bench\":\"scaling\",\"method\":\"%s\",\"mode\":\"%s\",\"sims\":%d,", method, mode, n;
    printf "\"collected_per_s\":%.4g,\"inserted_per_s\":%.4g,\"updates_per_s\":%.4g,\"utd\":%.4g,", collected, inserted, updates, utd;
    printf "\"cpu_learner\":%.3f,\"cpu_sims\":%.3f,\"cpu_policies\":%.3f,\"cpu_server\":%.3f,", cpu["learner"], cpu["sim"], cpu["policy"], cpu["server"];
    printf "\"window_s\":%.1f,\"blas\":\"%s\",\"openblas_coretype\":\"%s\"}\n", dt, blas, kernel;
  }'
}

for method in $methods; do
  for mode in $modes; do
    for n in $sims_list; do measure "$method" "$mode" "$n"; done
  done
done
