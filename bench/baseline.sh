#!/usr/bin/env bash
# Writes bench/baseline-2core.json (docs/performance.md, "Measured"): the large end (the bench
# scene at 10^4, 10^5 and 10^6 agents on 1 and 2 threads) and one-thread rows of five built-in
# scenarios as written, each row with the command that produced it and the load average when it
# started. Run it on an idle machine; absolute times move with the machine's load, ratios less.
#
# Usage: bench/baseline.sh [--out FILE] [--core N]   (COHORT= picks another binary)
# --core N: the one-thread rows run pinned to core N (taskset), for a machine whose cores differ
# in speed (a virtual machine's may); the two-thread rows always run on the cores they get.
set -euo pipefail
cd "$(dirname "$0")/.."
COHORT=${COHORT:-build/bin/cohort}
OUT=bench/baseline-2core.json
CORE=
while [[ $# -gt 0 ]]; do
  case $1 in
    --out) OUT=$2; shift 2 ;;
    --core) CORE=$2; shift 2 ;;
    -h | --help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "bench/baseline.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x $COHORT ]] || { echo "bench/baseline.sh: no $COHORT (build first: scripts/build.sh)" >&2; exit 2; }
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
# one ARGS...: the rows of `cohort bench ARGS --json`, each with its command and load average;
# pinned to --core when the rows are one thread's.
one() {
  local load pin=()
  load=$(cut -d' ' -f1 /proc/loadavg)
  [[ -n $CORE && " $* " == *" --threads 1 "* ]] && pin=(taskset -c "$CORE")
  ${pin[@]+"${pin[@]}"} "$COHORT" bench "$@" --json |
    /usr/bin/python3 -c '
import json, sys
rows = json.load(sys.stdin)
for r in rows if isinstance(rows, list) else [rows]:
    r["command"] = sys.argv[1]
    r["load_average"] = float(sys.argv[2])
    print(json.dumps(r))' "${pin[*]}${pin[*]:+ }build/bin/cohort bench $* --json" "$load" >>"$rows"
}
one --agents 10000 100000 1000000 --threads 1 --steps 20
one --agents 10000 100000 1000000 --threads 2 --steps 20
one --scenario rescue_mission --threads 1 --steps 6000 --warmup 10
for s in leader_failure formation_hexagon scaling_corridor heart_formation; do
  one --scenario "$s" --threads 1 --steps 2000 --warmup 10
done
/usr/bin/python3 -c '
import json, sys
print(json.dumps([json.loads(l) for l in open(sys.argv[1])], indent=2))' "$rows" >"$OUT"
echo "bench/baseline.sh: $(wc -l <"$rows") rows -> $OUT"
