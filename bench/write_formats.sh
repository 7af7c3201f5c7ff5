#!/usr/bin/env bash
# What writing a run costs in each output format: `cohort run` end to end (the step included),
# CPU seconds (user + sys, steadier than wall time on a shared machine), the peak RSS and the
# size of the files written, as one JSON object per line.
#
#   bench/write_formats.sh BIN [SCENARIO [ROUNDS [--set ...]]]
#   bench/write_formats.sh build/bin/cohort scale_swarms 3 --set generate.swarms=400
#
# The median of ROUNDS runs per configuration is printed; --no-replay keeps replay.html (the
# same for every format) out of the comparison.
set -euo pipefail
bin=${1:?usage: write_formats.sh BIN [SCENARIO [ROUNDS [--set ...]]]}
scenario=${2:-scale_swarms}
rounds=${3:-3}
shift $(($# < 3 ? $# : 3))
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

for config in "csv" "hdf5 --compression 1" "hdf5 --compression 0" "both"; do
  read -r format level <<<"${config/--compression /}"
  [[ $format != csv && -z ${level:-} ]] && level=1  # the default deflate level
  : >"$work/cpu"
  : >"$work/rss"
  for ((r = 0; r < rounds; r++)); do
    rm -rf "$work/run"
    /usr/bin/time -f "%U %S %M" -o "$work/time" "$bin" run "$scenario" --out "$work/run" --quiet \
      --no-replay --format "$format" ${level:+--compression "$level"} "$@"
    read -r user sys rss <"$work/time"
    echo "$user + $sys" | bc >>"$work/cpu"
    echo "$rss" >>"$work/rss"
  done
  bytes=$(du -sb --exclude=.cohort-run.json "$work/run" | cut -f1)
  data=0
  for f in trajectory.csv metrics.csv agent_metrics.csv run.h5; do
    [[ -f $work/run/$f ]] && data=$((data + $(stat -c %s "$work/run/$f")))
  done
  steps=$(sed -n 's/^ *"steps": \([0-9]*\).*/\1/p' "$work/run/summary.json" | head -1)
  agents=$(/usr/bin/python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["agents"]))' \
    "$work/run/scene.json")
  printf '{"scenario": "%s", "set": "%s", "format": "%s", "compression": %s, "agents": %s, ' \
    "$scenario" "$*" "$format" "${level:-null}" "$agents"
  printf '"steps": %s, "cpu_s": %s, "peak_rss_kib": %s, "folder_bytes": %s, "data_bytes": %s}\n' \
    "$steps" "$(median <"$work/cpu")" "$(median <"$work/rss")" "$bytes" "$data"
done
