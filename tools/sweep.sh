#!/usr/bin/env bash
# Hyperparameter sweep for a scene: one `taskff run` per value of one field and per
# seed, on a VALIDATION held-out set (seed 9001, 100 tasks, not the reporting set 777)
# and seeds that are not the reporting seeds, so that the choice is never tuned on the
# test set. Prints a Markdown table: the value, the median over seeds of R at each
# checkpoint (AT, default [100,250], and the last task), R at the last task per seed,
# and the median online ‖Y‖ of the last 50 tasks.
#
#   tools/sweep.sh SCENE FIELD "v1 v2 ..." [SEEDS] [-- extra --set arguments]
#   e.g. tools/sweep.sh scenes/fig5.json learner.options.rho "1e-7 1e-6 1e-5"
#        AT='[50,100]' tools/sweep.sh scenes/illustrative_ls.json learner.options.delta "1e-4 1e-3" "101 102 103"
set -euo pipefail
scene=$1 field=$2 values=$3 seeds=${4:-"101 102 103"}
shift 4 2>/dev/null || shift $#
extra=()
if [ "${1:-}" = "--" ]; then shift; for s in "$@"; do extra+=(--set "$s"); done; fi
taskff=${TASKFF:-build/taskff}
out=${SWEEP_OUT:-out/sweep}
at=${AT:-[100,250]}
header=0
for v in $values; do
  dirs=()
  for s in $seeds; do
    dir="$out/$(basename "$scene" .json)/${field//./_}_$v/seed_$s"
    mkdir -p "$(dirname "$dir")"
    if ! "$taskff" run "$scene" --out "$dir" --seed "$s" --no-plots --set "$field=$v" \
      --set heldout.seed=9001 --set heldout.count=100 --set "heldout.at=$at" "${extra[@]}" > "$dir.log" 2>&1; then
      echo "sweep: $field=$v, seed $s failed (see $dir.log)" >&2
      continue
    fi
    dirs+=("$dir")
  done
  python3 - "$field" "$v" "$header" "${dirs[@]}" <<'PY'
import json, statistics, sys
field, value, header, dirs = sys.argv[1], sys.argv[2], sys.argv[3] == "0", sys.argv[4:]
runs = [json.load(open(d + "/summary.json")) for d in dirs]
if not runs:
    print("| %s | (every run failed) |" % value)
    sys.exit()
ks = sorted(runs[0]["reduction_at"], key=int)
if header:
    print("| %s | %s | R at %s per seed | online ‖Y‖, last 50 (median) |" %
          (field, " | ".join("R at " + k for k in ks), ks[-1]))
    print("|---" * (len(ks) + 3) + "|")
median = statistics.median
print("| %s | %s | %s | %.4f |" % (
    value, " | ".join("%.2f" % median(r["reduction_at"][k] for r in runs) for k in ks),
    " ".join("%.2f" % r["reduction_at"][ks[-1]] for r in runs),
    median(r["online"]["mean_norm_y_last50"] for r in runs)))
PY
  header=1
done
