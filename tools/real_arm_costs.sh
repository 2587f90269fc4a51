#!/usr/bin/env bash
# What each non-ideality of scenes/arm2_real.json costs each learner (docs/results/arms.md):
# the papers' arm with one non-ideality at a time (and all of them, and none), learned by
# fixed interpolation of the nominal model, least squares and probed Gauss–Newton with the
# scene's settings, seed 1, 500 tasks, R at the end on the reporting held-out set. With
# CEILINGS=1, each plant's per-task ceiling (ρ = 5e-9) on the first CEILING_TASKS (10)
# held-out tasks too (minutes per plant with friction or limits); LEARNERS=0: those only.
#   tools/real_arm_costs.sh [TASKFF] [OUT]
set -euo pipefail
taskff=${1:-build/taskff} out=${2:-out/real_arm_costs}
scene=$(cd "$(dirname "$0")/../scenes" && pwd)/arm2_real.json
model="\"type\": \"arm\", \"model_path\": \"$(cd "$(dirname "$0")/../models" && pwd)/flexible_arm.xml\""
declare -A plants=(
  [ideal]="{$model}"
  [friction]="{$model, \"link_friction\": 0.3, \"link_damping\": 0.05, \"rotor_friction\": 1.0, \"drive_damping\": 0.5}"
  [limits]="{$model, \"torque_limit\": [12, 6]}"
  [delay]="{$model, \"delay\": 0.0075}"
  [stiffness]="{$model, \"stiffness\": 180}"
  [all]=""  # the scene's own plant
)
mkdir -p "$out"
ceiling_tasks=${CEILING_TASKS:-10}
learners=(fixed_nominal least_squares probed)
[ "${LEARNERS:-1}" = 0 ] && learners=()
for case in ideal friction limits delay stiffness all; do
  set_plant=()
  [ -n "${plants[$case]}" ] && set_plant=(--set "plant=${plants[$case]}")
  if [ "${CEILINGS:-0}" = 1 ]; then
    "$taskff" run "$scene" "${set_plant[@]}" --set 'learner={"name": "ceiling", "options": {"rho": 5e-9}}' \
      --set tasks.count=1 --set "heldout.count=$ceiling_tasks" --set 'heldout.at=[]' \
      --set 'compare.table_at=[]' --out "$out/${case}_ceiling" --threads 2 > "$out/${case}_ceiling.log" 2>&1
    python3 -c 'import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
print("%-10s %-14s R = %.2f  offline runs %d  %s" % (sys.argv[2], "ceiling", s["reduction"],
      s["plant_runs"]["offline"], json.dumps(s["learner_report"].get("stopped_by"))))' \
      "$out/${case}_ceiling" "$case"
  fi
  for learner in "${learners[@]}"; do
    # The learner of the scene's compare section with this label.
    spec=$(sed -e 's|//.*||' "$scene" | python3 -c 'import json, sys
s = json.load(sys.stdin)
print(json.dumps(next(l for l in s["compare"]["learners"] if l["label"] == sys.argv[1])))' "$learner")
    "$taskff" run "$scene" "${set_plant[@]}" --set "learner=$spec" --set 'heldout.at=[]' --set 'compare.table_at=[]' \
      --out "$out/${case}_$learner" --threads 2 > "$out/${case}_$learner.log" 2>&1
    python3 -c 'import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
r = s["plant_runs"]
runs = r["online"] + r["probe"] + r["offline"]
print("%-10s %-14s R = %.2f  learning runs %d" % (sys.argv[2], sys.argv[3], s["reduction"], runs))' \
      "$out/${case}_$learner" "$case" "$learner"
  done
done
