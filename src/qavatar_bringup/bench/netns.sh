# Hosts as network namespaces for the benchmarks that run across them (sourced): hosts joined by
# veth pairs to one bridge that floods no multicast, as test/multihost does, and the processes
# started on them. Needs root.
#   netns_require BENCH       exit 2 unless root with fast-discovery-server (fastdds-tools)
#   netns_node PACKAGE EXE    path of an installed node (exit 2 without the install sourced)
#   netns_stop                stops every pid in $pids (SIGTERM, up to 10 s, SIGKILL); empties it
#   cpu_ticks PID             user + system CPU ticks of a process so far (0 once it is gone)
#   netns_begin               a bridge namespace "<prefix>sw" for this process
#   netns_add_host NAME       namespace "<prefix>NAME" on the bridge; its address in $host_addr
#   netns_exec NAME CMD...    CMD in that namespace (exec: the pid is the command's)
#   netns_end                 removes every namespace of this process
netns_prefix="qabn$$_"
netns_subnet="10.$((150 + $$ % 50)).$(($$ / 50 % 250))."
netns_count=0
netns_begin() {
  ip netns add "${netns_prefix}sw"
  ip -n "${netns_prefix}sw" link add br0 type bridge mcast_snooping 0
  ip -n "${netns_prefix}sw" link set br0 up
}
netns_add_host() {
  netns_count=$((netns_count + 1))
  local ns="$netns_prefix$1" h="qb$$h$netns_count" s="qb$$s$netns_count"
  ip netns add "$ns"
  ip link add "$h" type veth peer name "$s"
  ip link set "$h" netns "$ns"
  ip link set "$s" netns "${netns_prefix}sw"
  ip -n "${netns_prefix}sw" link set "$s" master br0
  ip -n "${netns_prefix}sw" link set "$s" up
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$netns_subnet$netns_count/24" dev "$h"
  ip -n "$ns" link set "$h" up
  host_addr="$netns_subnet$netns_count"
  host_link="$h"
}
netns_exec() {
  local ns="$netns_prefix$1"; shift
  exec ip netns exec "$ns" "$@"
}
netns_end() {
  for ns in $(ip netns list | awk '{print $1}' | grep "^$netns_prefix" || true); do
    ip netns del "$ns"
  done
}

netns_require() {
  [ "$(id -u)" = 0 ] || { echo "qavatar bench $1: needs root (network namespaces)" >&2; exit 2; }
  command -v fast-discovery-server >/dev/null ||
    { echo "qavatar bench $1: fast-discovery-server not found (fastdds-tools)" >&2; exit 2; }
}
netns_node() {
  for p in ${CMAKE_PREFIX_PATH//:/ }; do
    [ -x "$p/lib/$1/$2" ] && { echo "$p/lib/$1/$2"; return; }
  done
  echo "qavatar bench: $2 not found: source install/setup.bash" >&2; exit 2
}
pids=()
# SIGTERM: a script's background jobs ignore SIGINT unless they install a handler.
netns_stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 40); do kill -0 "$p" 2>/dev/null || break; sleep 0.25; done
    kill -KILL "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  pids=()
}
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat" 2>/dev/null || echo 0; }
