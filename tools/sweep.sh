#!/usr/bin/env bash
# Hyperparameter sweep for a scene: one `taskff run` per value of one field and per
# seed, on a VALIDATION held-out set (seed 9001, not the reporting set 777) and seeds
# that are not the reporting seeds, so that the choice is never tuned on the test set.
# Prints a Markdown table: value, R per seed, median R, online ‖Y‖ of the last 50 tasks.
#
#   tools/sweep.sh SCENE FIELD "v1 v2 ..." [SEEDS] [-- extra --set arguments]
#   e.g. tools/sweep.sh scenes/fig5.json learner.options.rho "1e-7 1e-6 1e-5"
set -euo pipefail
scene=$1 field=$2 values=$3 seeds=${4:-"101 102 103"}
shift 4 2>/dev/null || shift $#
extra=()
if [ "${1:-}" = "--" ]; then shift; for s in "$@"; do extra+=(--set "$s"); done; fi
taskff=${TASKFF:-build/taskff}
out=${SWEEP_OUT:-out/sweep}
echo "| $field | R per seed ($seeds) | median R | online ‖Y‖, last 50 (median) |"
echo "|---|---|---|---|"
for v in $values; do
  rs=() online=()
  for s in $seeds; do
    dir="$out/$(basename "$scene" .json)/${field//./_}_$v/seed_$s"
    "$taskff" run "$scene" --out "$dir" --seed "$s" --no-plots --set "$field=$v" \
      --set heldout.seed=9001 --set heldout.count=100 --set 'heldout.at=[]' "${extra[@]}" > /dev/null 2>&1
    rs+=("$(sed -n 's/^  "reduction": \(.*\),$/\1/p' "$dir/summary.json")")
    online+=("$(sed -n 's/^    "mean_norm_y_last50": \(.*\),$/\1/p' "$dir/summary.json")")
  done
  med=$(printf '%s\n' "${rs[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
  onl=$(printf '%s\n' "${online[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
  printf '| %s | %s | %.2f | %.4f |\n' "$v" "$(printf '%.2f ' "${rs[@]}")" "$med" "$onl"
done
