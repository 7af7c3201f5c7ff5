#!/usr/bin/env bash
# trajectory.csv's yaw column: a unicycle's heading (rad), empty for the other dynamics. The
# heading must be the one the body moved with: the axle (the controlled point p less the
# lookahead l along the heading) never slides sideways, so each step's axle displacement is
# parallel to (cos yaw, sin yaw) at the start of the step.
source "$(dirname "$0")/lib.sh"

cat >"$WORK/car.yaml" <<'YAML'
name: yaw_check
duration: 6
dt: 0.01
controller: {k_f: 1.5, gamma: 0.3, switching: tanh, boundary_layer: 0.05}
kinds:
  car: {radius: 0.2, u_max: 1.5, dynamics: {type: unicycle, lookahead: 0.25}}
agents:
  - {id: L, role: leader, control: path, start: [0, 0], motion: {type: velocity, velocity: [0.3, 0.1]}}
  - {id: C, role: follower, kind: car, control: formation, offset: [-1, 1], hears: [L], start: [-3, 2], heading: 2.5}
YAML
expect_exit 0 "run a unicycle" -- "$COHORT" run "$WORK/car.yaml" --out "$WORK/run" --quiet
expect_text '^t,id,role,kind,x,y,z,vx,vy,vz,yaw$' <(head -1 "$WORK/run/trajectory.csv") "yaw header"
expect_text '^0,L,leader,,0,0,0,[^,]*,[^,]*,[^,]*,$' "$WORK/run/trajectory.csv" \
  "a single integrator's yaw is empty"
expect_text '^0,C,follower,car,-3,2,0,[^,]*,[^,]*,[^,]*,2.5$' "$WORK/run/trajectory.csv" \
  "the unicycle starts at its heading"
# Largest sideways slip of the axle over all steps, and how far the heading turned.
awk -F, -v l=0.25 '
  $2 == "C" {
    ax = $5 - l * cos($11); ay = $6 - l * sin($11)
    if (n++) {
      dx = ax - px; dy = ay - py
      side = dx * sin(pyaw) - dy * cos(pyaw); if (side < 0) side = -side
      if (side > worst) worst = side
    } else first = $11
    px = ax; py = ay; pyaw = $11; last = $11
  }
  END { turned = last - first; if (turned < 0) turned = -turned; printf "%d %.3g %.3g\n", n, worst, turned }
' "$WORK/run/trajectory.csv" >"$WORK/slip"
read -r rows worst turned <"$WORK/slip"
if [[ $rows -eq 601 ]] && awk -v w="$worst" -v t="$turned" 'BEGIN { exit !(w < 1e-9 && t > 0.5) }'; then
  passes=$((passes + 1))
else
  echo "FAIL: the axle slides sideways ($worst m over $rows rows) or the car never turned ($turned rad)"
  failures=$((failures + 1))
fi
finish
