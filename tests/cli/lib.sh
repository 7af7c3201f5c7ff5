# Shared by the CLI tests: $1 is the cohort binary, $2 a scratch folder of the test's own.
set -uo pipefail
COHORT=$1
WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK"
failures=0
passes=0

# expect_exit CODE DESCRIPTION -- CMD...: runs CMD, checks its exit code, keeps its stderr.
expect_exit() {
  local code=$1 what=$2
  shift 3
  "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  local got=$?
  if [[ $got -ne $code ]]; then
    echo "FAIL: $what: exit $got, expected $code"; sed 's/^/  stderr: /' "$WORK/stderr" | head -5
    failures=$((failures + 1))
    return 1
  fi
  passes=$((passes + 1))
}

# expect_text PATTERN FILE DESCRIPTION: FILE matches the extended regex PATTERN.
expect_text() {
  if grep -Eq -- "$1" "$2"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $3: no /$1/ in"; sed 's/^/  | /' "$2" | head -5
    failures=$((failures + 1))
  fi
}

finish() {
  echo "$passes passed, $failures failed"
  [[ $failures -eq 0 ]]
}
