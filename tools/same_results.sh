#!/usr/bin/env bash
# Checks that a change leaves every result file of every shipped scene byte-identical:
# runs each scene (shortened: 60 tasks, 20 held-out tasks; compare scenes on 2 seeds of 40
# tasks) and the full fig5 main job with two taskff binaries, and compares the folders.
# Wall-clock files (timing.*, the time column of comparison.md, the two time fields and
# the checksum of checkpoint.json) are left out, and so are the folders' markers (.taskff:
# the seal holds timing.*'s checksums), a checkpoint's record of its inputs (the paths
# of each side's own cache) and, in summary.json, the program's version and the plant's
# parameters (a listing added in 0.3.0, of what the scene ran with); files only one side
# has are listed, and a scene that one binary cannot run (a scene newer than it) is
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
# A checkpoint's payload without its times, its checksum and its inputs.
checkpoint() { python3 -c 'import json, sys
p = json.load(open(sys.argv[1]))["payload"]
for k in ("physics_s", "learner_s", "inputs"): p.pop(k, None)
print(json.dumps(p, sort_keys=True))' "$1"; }
# A summary without the program's version and the plant's parameters.
summary() { python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))
for k in ("version", "plant_parameters"): s.pop(k, None)
for e in s.get("events", []): e.pop("plant_parameters", None)
print(json.dumps(s, sort_keys=True, indent=1))' "$1"; }
diff <(list "$work/before") <(list "$work/after") || echo "(files only one side has: < before, > after)"
while read -r f; do
  [ -f "$work/after/$f" ] || continue
  case $f in
    */checkpoint.json) strip='checkpoint' ;;
    */summary.json) strip='summary' ;;
    */comparison.md) strip='s/\| [^|]* \|$//' ;;
    */sweep.csv) strip='s/,[^,]*$//' ;;  # its last column, total_s, is wall-clock
    *) strip='' ;;
  esac
  # A sweep plan (sweep.json, jobs.txt, slurm.sbatch, README.txt) names the program and
  # the folders it ran in: those two paths are the runs', not results.
  side() {
    case $strip in
      checkpoint | summary) "$strip" "$work/$1/$f" ;;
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
