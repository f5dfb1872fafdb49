# Hosts as network namespaces for the benchmarks (sourced): hosts joined by veth pairs to one
# bridge that floods no multicast, as test/multihost does. Needs root.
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
