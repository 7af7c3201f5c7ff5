#!/usr/bin/env bash
# DDS Security (docs/security.md). `cohort keys` makes a keystore in SROS2's layout — an identity
# CA, a permissions CA, signed governance, and for the world and each agent its own certificate
# and signed permissions — and never writes over a folder it did not make. With --security a
# lockstep run is `cohort run`'s byte for byte, and while it runs: a rogue without credentials,
# a rogue with a CA of its own, and an authenticated agent forging another agent's command, state
# and heartbeat have no effect.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}
KEYS=$WORK/keys

expect_exit 0 "keys $SCENARIO" -- "$COHORT" keys "$KEYS" "$SCENARIO"
for f in public/identity_ca.cert.pem public/permissions_ca.cert.pem private/identity_ca.key.pem \
  private/permissions_ca.key.pem enclaves/governance.p7s enclaves/cohort/world/cert.pem \
  enclaves/cohort/F1/key.pem enclaves/cohort/F1/permissions.p7s enclaves/cohort/F1/governance.p7s; do
  [[ -s $KEYS/$f ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: keys wrote no $f"; }
done
# The chain: each identity is the identity CA's, each signed document the permissions CA's.
openssl verify -CAfile "$KEYS/public/identity_ca.cert.pem" "$KEYS/enclaves/cohort/F1/cert.pem" \
  >/dev/null 2>&1 && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: F1's certificate is not the identity CA's"; }
if openssl verify -CAfile "$KEYS/public/permissions_ca.cert.pem" "$KEYS/enclaves/cohort/F1/cert.pem" >/dev/null 2>&1; then
  failures=$((failures + 1)); echo "FAIL: the permissions CA signs identities too (one CA, not two)"
else passes=$((passes + 1)); fi
for doc in enclaves/governance.p7s enclaves/cohort/F1/permissions.p7s; do
  openssl smime -verify -in "$KEYS/$doc" -CAfile "$KEYS/public/permissions_ca.cert.pem" -out /dev/null \
    >/dev/null 2>&1 && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: $doc is not signed by the permissions CA"; }
done
openssl x509 -in "$KEYS/enclaves/cohort/F1/cert.pem" -noout -subject >"$WORK/subject"
expect_text "CN ?= ?cohort_F1" "$WORK/subject" "F1's certificate names F1"
# F1 publishes only its own topics, never its sensors (the world's), and hears only its neighbours.
P=$KEYS/enclaves/cohort/F1/permissions.xml
expect_text "<publish><topics><topic>rt/cohort/F1/state</topic>" "$P" "F1 publishes its state"
if grep -o '<publish>.*</publish>' "$P" | grep -Eq 'sensors|rt/cohort/[^F]|rt/cohort/F[^1]' ||
  [[ $(grep -o '<topic>rt/cohort/F1/[a-z]*</topic>' <(grep '<publish>' "$P") | sort | tr -d '\n') != \
    "<topic>rt/cohort/F1/command</topic><topic>rt/cohort/F1/heartbeat</topic><topic>rt/cohort/F1/pose</topic><topic>rt/cohort/F1/state</topic>" ]]; then
  failures=$((failures + 1)); echo "FAIL: F1 may publish more than its own topics"; grep publish "$P"
else passes=$((passes + 1)); fi
expect_text "<default>DENY</default>" "$P" "anything not granted is denied"
# Keys of its own are refused.
mkdir -p "$WORK/theirs" && echo "mine" >"$WORK/theirs/notes.txt"
expect_exit 2 "keys refuses a folder it did not write" -- "$COHORT" keys "$WORK/theirs" "$SCENARIO"
expect_text "not written by .cohort keys." "$WORK/stderr" "the refusal says why"
[[ $(ls "$WORK/theirs") == notes.txt && $(cat "$WORK/theirs/notes.txt") == mine ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: keys touched a folder that was not its own"; }
# Its own keystore: keys again keeps both CAs (identities made before stay valid).
sum=$(md5sum <"$KEYS/public/identity_ca.cert.pem")
expect_exit 0 "keys again on its own keystore" -- "$COHORT" keys "$KEYS" "$SCENARIO" --quiet
[[ $(md5sum <"$KEYS/public/identity_ca.cert.pem") == "$sum" ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: keys again replaced the identity CA"; }
# A keystore of another CA, for the rogue that brings its own.
expect_exit 0 "keys of another CA" -- "$COHORT" keys "$WORK/evil" "$SCENARIO" --quiet
expect_exit 2 "a missing enclave is a clear error" -- \
  "$COHORT" agent "$SCENARIO" --id F1 --security "$WORK/nowhere" --domain "$DOMAIN"
expect_text "no enclave /cohort/F1" "$WORK/stderr" "the error names the enclave"
expect_exit 2 "launch checks every enclave first" -- \
  "$COHORT" launch rescue_mission --lockstep --security "$KEYS" --domain "$DOMAIN"
expect_text "has no enclave /cohort/[A-Za-z0-9_]+ for rescue_mission; make it with .cohort keys" \
  "$WORK/stderr" "launch names the missing enclave and how to make it"

# The secure run, with the rogues at work.
expect_exit 0 "run $SCENARIO" -- "$COHORT" run "$SCENARIO" --quiet --out "$WORK/run"
"$COHORT" launch "$SCENARIO" --lockstep --domain "$DOMAIN" --run-id secure --security "$KEYS" \
  --liveness-timeout 20 --out "$WORK/dds" >"$WORK/launch.log" 2>&1 &
launch=$!
for _ in $(seq 300); do grep -q "agents up" "$WORK/launch.log" && break; sleep 0.1; done
expect_text "DDS Security on" "$WORK/launch.log" "launch says security is on"
rogue=("$COHORT" rogue "$SCENARIO" --lockstep --domain "$DOMAIN" --run-id secure --seconds 120)
"${rogue[@]}" --forge command --target F1 >"$WORK/nocreds.log" 2>&1 &
nocreds=$!
"${rogue[@]}" --forge state --target F2 --security "$WORK/evil" --enclave F2 >"$WORK/evil.log" 2>&1 &
evil=$!
# An authenticated agent (F2's identity) forging F1's topics: its own permissions refuse it.
for forge in command state heartbeat; do
  expect_exit 3 "F2's identity forging F1's $forge" -- \
    "${rogue[@]}" --forge "$forge" --target F1 --security "$KEYS" --enclave F2
  expect_text "refused a writer on F1's $forge topic" "$WORK/stdout" "F2 may not write F1's $forge"
done
wait $launch; code=$?
kill -INT $nocreds $evil 2>/dev/null; wait $nocreds; wait $evil
[[ $code -eq 0 ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: secure launch exit $code"; tail -5 "$WORK/launch.log"; }
for r in nocreds evil; do
  expect_text "rogue: wrote [1-9][0-9]* forged .* \(last world step seen 0\)" "$WORK/$r.log" \
    "$r: the rogue wrote, and never even heard the world"
done
if same_trajectory "$WORK/run/trajectory.csv" "$WORK/dds/trajectory.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/secure lockstep: trajectory: /' "$WORK/compare"
else
  failures=$((failures + 1)); sed 's/^/FAIL: secure lockstep differs: /' "$WORK/compare"
fi
cmp -s "$WORK/run/trajectory.csv" "$WORK/dds/trajectory.csv" && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: secure trajectory.csv is not byte for byte run's"; }
cmp -s "$WORK/run/metrics.csv" "$WORK/dds/metrics.csv" && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: secure metrics.csv differs"; }
expect_text '"security": true' "$WORK/dds/summary.json" "the summary says security was on"
expect_text '"by_world": 0' "$WORK/dds/summary.json" "nothing forged even reached the world"
expect_text '"by_agents": 0' "$WORK/dds/summary.json" "nothing forged even reached an agent"
no_group_left "secure launch" "$WORK/launch.log"

# An external agent (X of tests/dds/fastdds_external.yaml, decided outside cohort) under security:
# its controller holds an enclave of its own that may write only X's topics, in the default
# partition where ROS 2 talks; a rogue without credentials and F1's identity cannot write X's
# commands. X goes where its controller sends it, the seven others are `cohort run`'s.
EXT="$(dirname "$0")/fastdds_external.yaml"
expect_exit 0 "keys for a scene with an external agent" -- "$COHORT" keys "$KEYS" "$EXT" --quiet
P=$KEYS/enclaves/cohort/X/permissions.xml
expect_text "<publish><topics><topic>rt/cohort/X/command</topic><topic>rt/cohort/X/state</topic><topic>rt/cohort/X/pose</topic></topics></publish>" \
  "$P" "X's controller publishes X's command, state and pose"
expect_text "<subscribe><topics><topic>rt/cohort/X/sensors</topic></topics></subscribe>" "$P" "X's controller reads X's sensors"
if grep -Eq 'partition|rt/cohort/[^X]' "$P"; then
  failures=$((failures + 1)); echo "FAIL: X's grant reaches beyond X's own topics in the default partition"; grep -E 'publish|subscribe' "$P"
else passes=$((passes + 1)); fi
W=$KEYS/enclaves/cohort/world/permissions.xml
expect_text "<subscribe><topics><topic>rt/cohort/X/command</topic></topics></subscribe>" "$W" \
  "the world reads X's command in the default partition"
expect_text "<publish><topics>.*<topic>rt/cohort/X/sensors</topic>.*</topics></publish>" "$W" "the world writes X's sensors"
expect_exit 0 "run with an external agent" -- "$COHORT" run "$EXT" --quiet --out "$WORK/ext_run"
rogue=("$COHORT" rogue "$EXT" --lockstep --domain "$DOMAIN" --run-id secure-ext --seconds 120)
# The rogue first listens 3 s for the world's clock (it never hears it): it forges all through the run.
"${rogue[@]}" --forge command --target X >"$WORK/ext_nocreds.log" 2>&1 &
nocreds=$!
sleep 3.5
"$COHORT" launch "$EXT" --lockstep --domain "$DOMAIN" --run-id secure-ext --security "$KEYS" \
  --liveness-timeout 20 --out "$WORK/ext" >"$WORK/ext.log" 2>&1 &
launch=$!
"${rogue[@]}" --forge answer --target X --security "$KEYS" --enclave X >"$WORK/answer.log" 2>&1 &
answer=$!
expect_exit 3 "F1's identity forging X's command" -- \
  "${rogue[@]}" --forge command --target X --security "$KEYS" --enclave F1
expect_text "refused a writer on X's command topic" "$WORK/stdout" "F1 may not write X's command"
wait $launch; code=$?
kill -INT $answer $nocreds 2>/dev/null; wait $answer; wait $nocreds
[[ $code -eq 0 ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: secure launch with an external agent: exit $code"; tail -5 "$WORK/ext.log"; }
expect_text "rogue: answered [1-9][0-9]* views of X" "$WORK/answer.log" "X's controller answered X's views"
expect_text "rogue: wrote [0-9]{3,} forged command samples as X" "$WORK/ext_nocreds.log" "the rogue wrote X's commands"
if awk -F, -v dt=0.01 '
    NR > 1 && $2 == "X" { k = int($1 / dt + 0.5); n++
      ex = 40 + 0.3 * k * dt; ey = 40 - 0.2 * k * dt
      d = $5 - ex; if (d < 0) d = -d; e = $6 - ey; if (e < 0) e = -e; if (e > d) d = e
      if (d > 1e-9 || $7 != 0) { print "X at step " k ": " $5 " " $6 " " $7 " vs " ex " " ey " 0"; exit 1 } }
    END { if (n < 301) { print "X has " n " rows"; exit 1 } }' "$WORK/ext/trajectory.csv"; then
  passes=$((passes + 1))
else failures=$((failures + 1)); echo "FAIL: X did not follow its own controller's commands"; fi
grep -v ',X,' "$WORK/ext/trajectory.csv" >"$WORK/ext_others.csv"
grep -v ',X,' "$WORK/ext_run/trajectory.csv" >"$WORK/run_others.csv"
if same_trajectory "$WORK/run_others.csv" "$WORK/ext_others.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/secure external: the others: /' "$WORK/compare"
else failures=$((failures + 1)); sed 's/^/FAIL: secure external: the others differ: /' "$WORK/compare"; fi
expect_text '"by_world": 0' "$WORK/ext/summary.json" "secure external: no forged command reached the world"
expect_text '"status": "completed"' "$WORK/ext/summary.json" "secure external: the run completed"
no_group_left "secure launch with an external agent" "$WORK/ext.log"
finish
