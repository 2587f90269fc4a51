#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz", clang) and runs each for a bounded time
# (FUZZ_SECONDS, default 20) with the JSON dictionary (tests/fuzz_json.dict) on a corpus
# seeded with the shipped scenes, a saved learner state, a checkpoint, inputs at the
# nesting limit and past it, a large one, the command-line lists (--grid, --seeds, --u,
# --tasks) and what a run's folder holds (its curve, a recorded motion, its marker and
# seal, a cache entry, a sweep plan). Prints the inputs each explored; exits non-zero on
# any crash (the crashing input is kept in the build folder).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-20}
# FUZZ_PRESET=asan: the sanitizer build, which also builds the fuzz targets (tools/test.sh
# uses it, so that CI compiles the libraries with clang once); default: the fuzz preset.
preset=${FUZZ_PRESET:-fuzz}
bd=build-$preset
bash tools/configure.sh "$preset" > /dev/null
# The corpus' state comes from the default build's taskff when there is one (the state
# format is the build's, not the compiler's); else the fuzz build makes its own.
taskff=build/taskff targets=(fuzz_scene fuzz_state fuzz_checkpoint fuzz_cli fuzz_files)
if [ ! -x "$taskff" ]; then taskff=$bd/taskff targets+=(taskff); fi
cmake --build --preset "$preset" -j "$(nproc)" --target "${targets[@]}" > /dev/null
corpus=$bd/corpus
rm -rf "$corpus" && mkdir -p "$corpus/scene" "$corpus/state" "$corpus/checkpoint" "$corpus/cli" \
  "$corpus/files"
cp scenes/*.json "$corpus/scene/"
# Nesting at the limit (64) and past it, and a large input, for every JSON target.
nest() { python3 -c "import sys; n = int(sys.argv[1]); print('[' * n + ']' * n)" "$1"; }
for target in scene checkpoint; do
  nest 64 > "$corpus/$target/nest64"; nest 65 > "$corpus/$target/nest65"
  python3 -c "print('[' + ','.join(['1.5e308'] * 400) + ']')" > "$corpus/$target/large"
done
# Real states: short runs of the prototypes of tests/fuzz_state.cc (the papers' and the
# least-squares learner on the illustrative plant, probed Gauss–Newton on it, single-task),
# small so that mutating them is quick; then the sealed file (first byte odd), each
# learner's own state (first byte 0, second the prototype) and the whole payload (0x1E).
payload() { sed -e 's/^.*"payload"://' -e 's/}$//' "$1"; }
prototypes=("illustrative" "illustrative_ls --set learner.options.nodes=[2,2]"
  "fig5_probe --set plant={\"type\":\"analytic\"} --set learner.options.nodes=[3,3]" "single_task")
for learner in 0 1 2 3; do
  read -r scene settings <<< "${prototypes[$learner]}"
  run=$bd/state_run_$scene
  rm -rf "$run"
  # shellcheck disable=SC2086  # the settings are words
  "$taskff" run scenes/$scene.json --out "$run" --no-plots $settings \
    --set tasks.count=3 --set 'heldout.at=[]' --set heldout.count=2 > /dev/null 2>&1
  { printf '\001\000'; cat "$run/learner_state.json"; } > "$corpus/state/sealed_$scene"
  { printf "\\000\\$(printf %o $learner)"; payload "$run/learner_state.json" |
      python3 -c "import json, sys; print(json.dumps(json.load(sys.stdin)['learner']))"; } \
    > "$corpus/state/learner_$scene"
  { printf '\036\000'; payload "$run/learner_state.json"; } > "$corpus/state/payload_$scene"
  { printf '\001'; cat "$run/checkpoint.json"; } > "$corpus/checkpoint/sealed_$scene"
  { printf '\000'; payload "$run/checkpoint.json"; } > "$corpus/checkpoint/payload_$scene"
done
{ printf '\000\000'; nest 65; } > "$corpus/state/nest65"
# A run's folder, as the readers of fuzz_files see it: the first byte picks the reader.
run=$bd/state_run_illustrative
{ printf '\000'; cat "$run/curve.csv"; } > "$corpus/files/curve"
{ printf '\000'; head -c 200 "$run/curve.csv"; } > "$corpus/files/curve_cut"
{ printf '\001'; head -20 "$run/test_motion_learned.csv" 2> /dev/null || echo "t,q1"; } > "$corpus/files/motion"
{ printf '\002'; cat "$run/.taskff"; } > "$corpus/files/marker"
cache=$bd/fuzz_cache
rm -rf "$cache" "$bd/fuzz_cached" "$bd/fuzz_sweep"
"$taskff" run scenes/illustrative.json --out "$bd/fuzz_cached" --no-plots --cache "$cache" \
  --set learner.name=fixed_interpolation --set 'learner.options={"nodes":[2,2],"width":0.6}' \
  --set tasks.count=2 --set 'heldout.at=[]' --set heldout.count=2 > /dev/null 2>&1
for entry in "$cache"/*.json; do { printf '\003'; cat "$entry"; } > "$corpus/files/cache_entry"; done
"$taskff" sweep scenes/illustrative.json --plan --out "$bd/fuzz_sweep" --grid learner.options.rho=1,2 \
  --seeds 1-3 > /dev/null 2>&1
{ printf '\004'; cat "$bd/fuzz_sweep/sweep.json"; } > "$corpus/files/plan"
# The CLI lists: the first byte picks the parser (grid, seeds, numbers, tasks).
printf '\000learner.options.rho=1e-7,1e-6' > "$corpus/cli/grid"
printf '\000plant.stiffness=[160,200],180' > "$corpus/cli/grid_array"
printf '\0011-5,9' > "$corpus/cli/seeds"
printf '\00101,1' > "$corpus/cli/seeds_leading_zero"  # once aborted: a JSON parser's exception
printf '\0021,2,3,4,5,6,7,8,9,10,11,12' > "$corpus/cli/numbers"
printf '\0031.5,1.8,0.3;1.2,2.0,-0.4' > "$corpus/cli/tasks"
status=0
for target in scene state checkpoint cli files; do
  log=$bd/fuzz_$target.log
  dict=()
  if [ "$target" != cli ]; then dict=(-dict="$PWD/tests/fuzz_json.dict"); fi
  # The cache reader's notices ("…: recomputing") would flood the log: its stderr closed.
  if [ "$target" = files ]; then dict+=(-close_fd_mask=2); fi
  if (cd "$bd" && ./fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
        "${dict[@]}" -print_final_stats=1 "corpus/$target" > "fuzz_$target.log" 2>&1); then
    echo "fuzz_$target: no crash in ${seconds} s, $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') inputs"
  else
    echo "fuzz_$target: FAILED (see $log and the crash-* input in $bd/)"
    grep -E "ERROR|SUMMARY" "$log" | head -5
    status=1
  fi
done
exit $status
