#!/usr/bin/env bash
# Namespace "hosts" for the multihost tests: one network namespace per host, each with a veth
# pair to a bridge that lives in a namespace of its own. Every interface is created inside the
# namespaces (never in the caller's), so the host's own interfaces and routes are never touched.
#
#   netns.sh up PREFIX SUBNET N     hosts PREFIX-h1..hN at SUBNET.1..N (SUBNET: "10.77.14")
#   netns.sh down PREFIX            removes every namespace named PREFIX-* (and what is in it)
#   netns.sh link PREFIX I up|down  the bridge-side veth of host I (a cable pulled / plugged)
#   netns.sh stale                  removes namespaces "mh<pid>-*" whose <pid> no longer runs
#   netns.sh watch PREFIX           (started by `up`) removes PREFIX's namespaces once <pid> ends
#
# PREFIX is "mh<pid of the owner>". Every exit path of the owner removes everything: its own
# cleanup (RAII in the tests), else the watcher `up` leaves behind (the owner was SIGKILLed or
# timed out), else the next run's `stale`. `down` SIGKILLs what still runs inside first.
# Exit status non-zero on any failure; `up` removes what it made when it fails (trap).
set -euo pipefail

die() { echo "netns.sh: $*" >&2; exit 2; }

need_root() {
  if ! ip netns add "mhprobe$$" 2>/dev/null; then
    echo "netns.sh: cannot create network namespaces (needs CAP_NET_ADMIN)" >&2
    exit 77
  fi
  ip netns del "mhprobe$$"
}

down() {
  local prefix=$1 ns
  for ns in $(ip netns list | awk '{print $1}' | grep -E "^${prefix}-" || true); do
    # Processes still inside get SIGKILL by PID (ip netns pids), then the namespace goes.
    for pid in $(ip netns pids "$ns" 2>/dev/null || true); do
      kill -KILL "$pid" 2>/dev/null || true
    done
    ip netns del "$ns" 2>/dev/null || true
  done
}

up() {
  local prefix=$1 subnet=$2 count=$3 i
  [[ $prefix =~ ^mh[0-9]+$ ]] || die "prefix '$prefix' must be mh<pid>"
  [[ $subnet =~ ^10\.[0-9]+\.[0-9]+$ ]] || die "subnet '$subnet' must be 10.X.Y (a private /24)"
  [[ $count =~ ^[0-9]+$ ]] && ((count >= 1 && count <= 16)) || die "host count '$count' not 1-16"
  need_root
  trap 'down "$prefix"' ERR
  local bridge_ns="${prefix}-br"
  ip netns add "$bridge_ns"
  ip -n "$bridge_ns" link set lo up
  ip -n "$bridge_ns" link add br0 type bridge
  ip -n "$bridge_ns" link set br0 up
  for ((i = 1; i <= count; ++i)); do
    local host_ns="${prefix}-h${i}"
    ip netns add "$host_ns"
    ip -n "$host_ns" link set lo up
    # Both ends are made in the bridge namespace; one end moves to the host namespace.
    ip -n "$bridge_ns" link add "ph${i}" type veth peer name eth0 netns "$host_ns"
    ip -n "$bridge_ns" link set "ph${i}" master br0 up
    ip -n "$host_ns" addr add "${subnet}.${i}/24" dev eth0
    ip -n "$host_ns" link set eth0 up
  done
  trap - ERR
  # Detached (own session, no inherited output): outlives the owner, ends with the namespaces.
  setsid bash "$0" watch "$prefix" < /dev/null > /dev/null 2>&1 &
}

watch() {
  local prefix=$1 pid=${1#mh}
  while kill -0 "$pid" 2>/dev/null && ip netns list | grep -q "^${prefix}-"; do
    sleep 0.5
  done
  down "$prefix"
}

link() {
  local prefix=$1 index=$2 state=$3
  [[ $state == up || $state == down ]] || die "link state '$state' is not up|down"
  ip -n "${prefix}-br" link set "ph${index}" "$state"
}

stale() {
  local ns pid
  for ns in $(ip netns list | awk '{print $1}' | grep -E '^mh[0-9]+-' || true); do
    pid=${ns#mh}
    pid=${pid%%-*}
    if ! kill -0 "$pid" 2>/dev/null; then
      down "mh${pid}"
    fi
  done
}

case "${1:-}" in
  up) (($# == 4)) || die "usage: up PREFIX SUBNET N"; up "$2" "$3" "$4" ;;
  down) (($# == 2)) || die "usage: down PREFIX"; down "$2" ;;
  link) (($# == 4)) || die "usage: link PREFIX I up|down"; link "$2" "$3" "$4" ;;
  stale) stale ;;
  watch) (($# == 2)) || die "usage: watch PREFIX"; watch "$2" ;;
  *) die "usage: netns.sh up|down|link|stale ..." ;;
esac
