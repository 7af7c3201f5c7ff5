#!/usr/bin/env bash
# Across hosts: two network namespaces joined by a veth pair stand for two machines. The world and
# some agents run in one, the other agents in the other, each process on that namespace's veth
# (multicast discovery, as on a LAN); discovery works and the lockstep run still reproduces
# `cohort run`. The namespaces, the link and its addresses are this test's own and are removed at
# the end. Skipped (exit 77) only where the kernel or the sandbox refuses `ip netns`.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}
A="cohort-t$$-a"
B="cohort-t$$-b"
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$A" 2>/dev/null
  ip netns del "$B" 2>/dev/null
}
trap cleanup EXIT

if [[ $(id -u) -ne 0 ]] || ! command -v ip >/dev/null; then
  echo "SKIP: the network namespace test needs root and iproute2's ip"; exit 77
fi
if ! ip netns add "$A" 2>"$WORK/netns.err"; then
  echo "SKIP: this kernel refuses network namespaces (ip netns add: $(cat "$WORK/netns.err"))"; exit 77
fi
if ! ip netns exec "$A" true 2>"$WORK/netns.err"; then
  echo "SKIP: this sandbox refuses to enter a network namespace (ip netns exec: $(cat "$WORK/netns.err"))"; exit 77
fi
ip netns add "$B" || { echo "FAIL: a second namespace"; exit 1; }
ip link add veth-a netns "$A" type veth peer name veth-b netns "$B" ||
  { echo "SKIP: this kernel refuses veth pairs between namespaces"; exit 77; }
# A /30 of the test's own, inside its own namespaces only: nothing else is reachable from there.
ip -n "$A" addr add 10.231.0.1/30 dev veth-a
ip -n "$B" addr add 10.231.0.2/30 dev veth-b
for ns in "$A" "$B"; do ip -n "$ns" link set lo up; done
ip -n "$A" link set veth-a up multicast on
ip -n "$B" link set veth-b up multicast on
if ip netns exec "$A" ping -c 1 -W 2 10.231.0.2 >/dev/null 2>&1; then passes=$((passes + 1)); else
  echo "note: no ping between the namespaces (ping missing or ICMP refused); going on"
fi

expect_exit 0 "run $SCENARIO" -- "$COHORT" run "$SCENARIO" --quiet --out "$WORK/run"
mapfile -t ids < <("$COHORT" validate "$SCENARIO" | awk '/^id /{on=1; next} on && !NF {exit} on {print $1}')
[[ ${#ids[@]} -ge 2 ]] || { echo "FAIL: no agents listed for $SCENARIO"; exit 1; }

common=(--lockstep --domain "$DOMAIN" --startup-timeout 60 --liveness-timeout 20)
ip netns exec "$A" "$COHORT" world "$SCENARIO" "${common[@]}" --iface veth-a --out "$WORK/dds" \
  >"$WORK/world.log" 2>&1 &
world=$!
pids+=("$world")
# Every other agent on the far side: their messages to each other and to the world cross the link.
for k in "${!ids[@]}"; do
  if ((k % 2 == 0)); then ns=$B; dev=veth-b; else ns=$A; dev=veth-a; fi
  ip netns exec "$ns" "$COHORT" agent "$SCENARIO" "${common[@]}" --iface "$dev" --id "${ids[$k]}" \
    >"$WORK/agent-$k.log" 2>&1 &
  pids+=($!)
done
wait "$world"; code=$?
if [[ $code -eq 0 ]]; then passes=$((passes + 1)); else
  failures=$((failures + 1)); echo "FAIL: world across namespaces exited $code"; tail -5 "$WORK/world.log"
  for f in "$WORK"/agent-*.log; do tail -2 "$f"; done
fi
expect_text "agents up" "$WORK/world.log" "every agent was discovered across the link"
# The traffic did cross the link: one state, view and command per agent and step at least.
packets=$(ip netns exec "$A" cat /sys/class/net/veth-a/statistics/tx_packets)
steps=$(wc -l <"$WORK/run/metrics.csv")
if [[ $packets -ge $steps ]]; then passes=$((passes + 1)); echo "veth-a sent $packets packets over $steps steps"
else failures=$((failures + 1)); echo "FAIL: only $packets packets crossed the link for $steps steps"; fi
if [[ -f "$WORK/dds/trajectory.csv" ]] && same_trajectory "$WORK/run/trajectory.csv" "$WORK/dds/trajectory.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/trajectory: /' "$WORK/compare"
else
  failures=$((failures + 1)); echo "FAIL: the trajectory across namespaces differs from run"; cat "$WORK/compare" 2>/dev/null
fi
finish
