#!/usr/bin/env bash
# qavatar bench discovery_server [--participants "4 8 16"] [--settle S] [--window S]
# What a Fast DDS discovery server costs per participant: the server on a host of its own (a
# network namespace), N sim_nodes (a participant each, with their topics' endpoints) on another,
# discovering through it. Per N: the bytes through the server's link while the N join (start to
# --settle s after the last is ready, default 10), then over --window s (default 30) of steady
# state its CPU share (1.0 = a core), resident memory and bytes per second in and out. One JSON
# object per N. Needs root (ip netns) and fastdds-tools; run with the install sourced.
set -euo pipefail
participants="4 8 16"; settle=10; window=30
usage() { echo "usage: qavatar bench discovery_server [--participants \"4 8 16\"] [--settle S] [--window S]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --participants) participants=$2; shift 2 ;;
    --settle) settle=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    *) usage ;;
  esac
done
for n in $participants $settle $window; do case "$n" in ''|*[!0-9]*) usage ;; esac; done
. "$(dirname "$0")/netns.sh"
netns_require discovery_server
sim_node=$(netns_node qavatar_sim sim_node)
tmp=$(mktemp -d)
trap 'netns_stop; netns_end; rm -rf "$tmp"' EXIT
netns_begin
netns_add_host server
server_addr=$host_addr server_link=$host_link
netns_add_host nodes
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((160 + $$ % 60))}
export ROS_DISCOVERY_SERVER="$server_addr:11811"
ticks=$(getconf CLK_TCK)
link_bytes() {  # rx + tx bytes of the server's link
  ip netns exec "${netns_prefix}server" \
    sh -c "echo \$((\$(cat /sys/class/net/$server_link/statistics/rx_bytes) + \$(cat /sys/class/net/$server_link/statistics/tx_bytes)))"
}

for n in $participants; do
  b_start=$(link_bytes)
  netns_exec server fast-discovery-server -i 0 -l "$server_addr" -p 11811 > "$tmp/server.log" 2>&1 &
  server=$!
  pids+=("$server")
  for ((i = 0; i < n; i++)); do
    netns_exec nodes "$sim_node" -p namespace:=arm_$i -p env_id:=$i > "$tmp/sim_$i.log" 2>&1 &
    pids+=($!)
  done
  for ((i = 0; i < n; i++)); do
    for _ in $(seq 1 240); do grep -q "sim_node ready" "$tmp/sim_$i.log" && break; sleep 0.25; done
  done
  sleep "$settle"
  b0=$(link_bytes)
  c0=$(cpu_ticks "$server")
  w0=$(date +%s.%N)
  sleep "$window"
  b1=$(link_bytes)
  c1=$(cpu_ticks "$server")
  w1=$(date +%s.%N)
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$server/status")
  netns_stop
  awk -v n="$n" -v bs="$b_start" -v b0="$b0" -v b1="$b1" -v c0="$c0" -v c1="$c1" -v t="$ticks" \
      -v w0="$w0" -v w1="$w1" -v rss="$rss" 'BEGIN {
    dt = w1 - w0;
    printf "{\"bench\":\"discovery_server\",\"participants\":%d,\"startup_bytes\":%d,", n, b0 - bs;
    printf "\"steady_bytes_per_s\":%.4g,\"server_cpu\":%.4f,\"server_rss_kib\":%d,\"window_s\":%.1f}\n",
      (b1 - b0) / dt, (c1 - c0) / t / dt, rss, dt;
  }'
done
