#!/usr/bin/env bash
# Checks that a change leaves every result file of every shipped scene byte-identical:
# runs each scene (shortened: 60 tasks, 20 held-out tasks; compare scenes on 2 seeds of 40
# tasks) and the full fig5 main job with two taskff binaries, and compares the folders.
# Wall-clock files (timing.*, the time column of comparison.md, the two time fields and
# the checksum of checkpoint.json) are left out, and so are the folders' markers (.taskff:
# the seal holds timing.*'s checksums), a checkpoint's record of its inputs (the paths
# of each side's own cache) and, in summary.json, the program's version and the plant's
# parameters (a listing added in 0.3.0, of what the scene ran with), and a count of runs
# of an offline model apart from the plant that is zero (`model` in plant_runs, and
# sweep.csv's runs_model column, added in 0.3.0); files only one side has are listed, and a scene that one binary cannot run (a scene newer than it) is
# reported and skipped.
#   tools/same_results.sh BEFORE_TASKFF AFTER_TASKFF [WORKDIR]
# SCENES="fig5 noise …" runs only those scenes (names without .json), e.g. to leave out
# the scenes whose offline fits take many minutes; REUSE_BEFORE=1 keeps the first
# binary's outputs of an earlier comparison in the same WORKDIR.
set -euo pipefail
before=$1 after=$2 work=${3:-$(mktemp -d)}
scenes=$(cd "$(dirname "$0")/../scenes" && pwd)
run_all() {  # binary, folder
  local bin=$1 out=$2 n events
  rm -rf "$out" && mkdir -p "$out"
  # Each side its own empty offline cache: neither reads the other's node optima or fits.
  export TASKFF_CACHE="$out.cache"
  rm -rf "$TASKFF_CACHE"
  for f in "$scenes"/*.json; do
    n=$(basename "$f" .json)
    if [ -n "${SCENES:-}" ] && [[ " $SCENES " != *" $n "* ]]; then continue; fi
    events=()  # a scene with events keeps one, inside the shortened run
    if grep -q '"events"' "$f"; then events=(--set 'events=[{"at":30,"set":{"plant.stiffness":[160,200]}}]'); fi
    if grep -q '"compare"' "$f"; then
      "$bin" compare "$f" --out "$out/$n" --jobs 2 --set tasks.count=40 --set heldout.count=20 "${events[@]}" \
        --set 'heldout.at=[0,20]' --set 'compare.seeds=[1,2]' --set 'compare.table_at=[20]' > "$out/$n.log" 2>&1
    elif [ "$(grep -o '"count": *[0-9]*' "$f" | head -1 | grep -o '[0-9]*$')" -le 60 ]; then
      "$bin" run "$f" --out "$out/$n" --threads 2 --set heldout.count=20 --set 'heldout.at=[0,10]' > "$out/$n.log" 2>&1
    else
      "$bin" run "$f" --out "$out/$n" --threads 2 --set tasks.count=60 --set heldout.count=20 "${events[@]}" \
        --set 'heldout.at=[0,30]' > "$out/$n.log" 2>&1
    fi || echo "$bin: $n failed (see $out/$n.log)"
  done
  "$bin" run "$scenes/fig5.json" --out "$out/fig5_full" --threads 2 > "$out/fig5_full.log" 2>&1
}
if [ "${REUSE_BEFORE:-0}" = 1 ] && [ -d "$work/before" ]; then
  echo "same_results: the outputs of the first binary kept from an earlier comparison in $work/before"
else
  run_all "$before" "$work/before"
fi
run_all "$after" "$work/after"
status=0 same=0
list() { (cd "$1" && find . -type f ! -name '*.log' ! -name '*.lock' ! -name 'timing.csv' ! -name 'timing.json' ! -name '.taskff' | sort); }
# Counts of runs without a zero count of model runs (in every object that has one).
no_zero_model='
def no_zero_model(x):
    if isinstance(x, dict):
        if x.get("model") == 0 and "offline" in x: x.pop("model")
        for v in x.values(): no_zero_model(v)
    elif isinstance(x, list):
        for v in x: no_zero_model(v)
'
# A checkpoint's payload without its times, its checksum, its inputs and its count of model
# runs (recorded since 0.3.0).
checkpoint() { python3 -c "import json, sys
$no_zero_model"'
p = json.load(open(sys.argv[1]))["payload"]
for k in ("physics_s", "learner_s", "inputs", "model_runs"): p.pop(k, None)
no_zero_model(p)
print(json.dumps(p, sort_keys=True))' "$1"; }
# A summary without the program's version and the plant's parameters.
summary() { python3 -c "import json, sys
$no_zero_model"'
s = json.load(open(sys.argv[1]))
for k in ("version", "plant_parameters"): s.pop(k, None)
for e in s.get("events", []): e.pop("plant_parameters", None)
no_zero_model(s)
print(json.dumps(s, sort_keys=True, indent=1))' "$1"; }
# sweep.csv without its wall-clock last column (total_s) and a runs_model column of zeros.
sweep_csv() { python3 -c 'import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = {len(rows[0]) - 1}
if "runs_model" in rows[0]:
    m = rows[0].index("runs_model")
    if all(r[m] == "0" for r in rows[1:]): drop.add(m)
w = csv.writer(sys.stdout, lineterminator="\n")
for r in rows: w.writerow([c for i, c in enumerate(r) if i not in drop])' "$1"; }
diff <(list "$work/before") <(list "$work/after") || echo "(files only one side has: < before, > after)"
while read -r f; do
  [ -f "$work/after/$f" ] || continue
  case $f in
    */checkpoint.json) strip='checkpoint' ;;
    */summary.json) strip='summary' ;;
    */comparison.md) strip='s/\| [^|]* \|$//' ;;
    */sweep.csv) strip='sweep_csv' ;;
    *) strip='' ;;
  esac
  # A sweep plan (sweep.json, jobs.txt, slurm.sbatch, README.txt) names the program and
  # the folders it ran in: those two paths are the runs', not results.
  side() {
    case $strip in
      checkpoint | summary | sweep_csv) "$strip" "$work/$1/$f" ;;
      *) sed -E "$strip" "$work/$1/$f" ;;
    esac |
      sed -e "s|$2|TASKFF|g" -e "s|$work/$1|WORK|g"
  }
  if cmp -s <(side before "$before") <(side after "$after"); then
    same=$((same + 1))
  else
    echo "DIFFERS $f"
    status=1
  fi
done < <(list "$work/before")
echo "$same files identical (outputs in $work)"
exit $status
