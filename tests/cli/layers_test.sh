#!/usr/bin/env bash
# The layering of docs/ARCHITECTURE.md, checked on the include graph: dependencies point
# downward. The agent's vocabulary (agent/params.hpp, agent/vocabulary.hpp) rests on the spec
# alone; the layers of the decision (control, avoidance, safety, resilience, mission) and those
# beside them (metrics, geometry, spatial, graph, dynamics, the Model and the State) never reach
# the decision (agent/decision.hpp, agent.hpp), the simulator or the writers, through any chain
# of includes, in their headers or their sources.
source "$(dirname "$0")/lib.sh"
SRC=${COHORT_SOURCE_DIR:?COHORT_SOURCE_DIR names the source tree}

# Every file a file reaches through quoted includes ("cohort/..." from include/, the rest from
# src/ or beside the file), itself included; the generated export header is not in the tree.
declare -A seen direct
includes() {  # the files FILE includes directly, resolved, once per file
  local file=$1 inc target list=""
  while IFS= read -r inc; do
    if [[ $inc == cohort/* ]]; then target=$SRC/include/$inc
    elif [[ -f $SRC/src/$inc ]]; then target=$SRC/src/$inc
    else target=$(dirname "$file")/$inc; fi
    [[ -f $target ]] && list+="$(realpath "$target")"$'\n'
  done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file")
  direct[$file]=$list
}
reach() {
  local file=$1 next
  [[ -n ${seen[$file]:-} ]] && return
  seen[$file]=1
  [[ -n ${direct[$file]+set} ]] || includes "$file"
  while IFS= read -r next; do
    [[ -n $next ]] && reach "$next"
  done <<<"${direct[$file]}"
}
# Read every file's includes once, here, so the closures (in subshells) only look them up.
while IFS= read -r f; do includes "$(realpath "$f")"; done < <(find "$SRC/include" "$SRC/src" -name '*.[ch]pp')
closure() {  # closure FILE: prints what FILE reaches, relative to the tree
  seen=()
  reach "$(realpath "$1")"
  local f
  for f in "${!seen[@]}"; do echo "${f#"$SRC"/}"; done | sort
}

# expect_none FILE DESCRIPTION REGEX: nothing FILE reaches matches REGEX.
expect_none() {
  local bad
  bad=$(closure "$1" | grep -E -- "$3")
  if [[ -z $bad ]]; then passes=$((passes + 1))
  else failures=$((failures + 1)); echo "FAIL: ${1#"$SRC"/} $2:"; sed 's/^/  /' <<<"$bad"; fi
}

# The check itself works: the top header and the simulator do reach the decision.
for top in include/cohort/agent.hpp include/cohort/simulation.hpp; do
  reached=$(closure "$SRC/$top")  # whole, so grep -q cannot cut the pipe (pipefail)
  if grep -qx include/cohort/agent/decision.hpp <<<"$reached"; then passes=$((passes + 1))
  else failures=$((failures + 1)); echo "FAIL: $top does not reach agent/decision.hpp"; fi
done

# The vocabulary: the spec, the vectors and itself, nothing else.
for f in "$SRC"/include/cohort/agent/params.hpp "$SRC"/include/cohort/agent/vocabulary.hpp; do
  extra=$(closure "$f" | grep -Ev '^include/cohort/(spec|error|vec3|agent/params|agent/vocabulary)\.hpp$')
  if [[ -z $extra ]]; then passes=$((passes + 1))
  else failures=$((failures + 1)); echo "FAIL: ${f#"$SRC"/} reaches:"; sed 's/^/  /' <<<"$extra"; fi
done

# The layers below the decision, headers and sources.
above='^(include/cohort/(agent\.hpp|agent/decision\.hpp|simulation\.hpp|network/|io/)|src/(simulation|io/|network/))'
lower=(control avoidance safety resilience mission metrics geometry spatial graph dynamics)
count=0
for layer in "${lower[@]}"; do
  for f in "$SRC"/include/cohort/"$layer"/*.hpp "$SRC"/src/"$layer"/*.cpp "$SRC"/src/"$layer"/*.hpp; do
    [[ -f $f ]] || continue
    expect_none "$f" "reaches the decision or what is above it" "$above"
    count=$((count + 1))
  done
done
for f in model.hpp state.hpp; do
  expect_none "$SRC/include/cohort/$f" "reaches the decision or what is above it" "$above"
done
# Every layer was looked at (a renamed folder must not make the check pass vacuously).
if [[ $count -ge 30 ]]; then passes=$((passes + 1))
else failures=$((failures + 1)); echo "FAIL: only $count files in the lower layers"; fi

finish
