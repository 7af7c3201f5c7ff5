# Shared by the DDS tests: $1 is the cohort binary, $2 a scratch folder, $3 a DDS domain id of the
# test's own. A discovery tag of the test's own too, so tests running at once (or another checkout's
# tests on this machine) never hear each other.
source "$(dirname "${BASH_SOURCE[0]}")/../cli/lib.sh"
DOMAIN=${3:-0}
export COHORT_DDS_TAG="cohort-test-$(basename "$0" .sh)-$$"

# same_trajectory A B: the two trajectory.csv have the same rows and every number within 1e-9.
same_trajectory() {
  awk -F, -v tol=1e-9 '
    NR == FNR { a[FNR] = $0; n = FNR; next }
    {
      if (!(FNR in a)) { print "extra row " FNR; bad = 1; exit }
      split(a[FNR], x, ",")
      if (length(x) != NF) { print "row " FNR ": " length(x) " vs " NF " fields"; bad = 1; exit }
      for (i = 1; i <= NF; i++) {
        if (x[i] == $i) continue
        d = x[i] - $i; if (d < 0) d = -d
        if (x[i] + 0 != x[i] || d > tol) { print "row " FNR " field " i ": " x[i] " vs " $i; bad = 1; exit }
        if (d > worst) worst = d
      }
      m = FNR
    }
    END {
      if (!bad && m != n) { print "rows: " n " vs " m; bad = 1 }
      if (!bad) printf "rows %d, largest difference %g\n", m, worst + 0
      exit bad
    }' "$1" "$2"
}

# The process group `cohort launch` put its children in (from its log), and whether any of them is
# still running. Tests look for and stop only those: by process group, never by name.
launch_group() { grep -oE 'process group [0-9]+' "$1" | head -1 | grep -oE '[0-9]+$'; }
group_running() { [[ -n "$1" ]] && pgrep -g "$1" >/dev/null; }
# no_group_left WHAT LOG: every process launch started is gone within 5 s.
no_group_left() {
  local g; g=$(launch_group "$2")
  for _ in $(seq 50); do group_running "$g" || { passes=$((passes + 1)); return 0; }; sleep 0.1; done
  failures=$((failures + 1)); echo "FAIL: $1: processes left running:"; pgrep -ag "$g"
  kill -KILL -- "-$g" 2>/dev/null
  return 1
}
