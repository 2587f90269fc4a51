#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz", clang) and runs each for a bounded time
# (FUZZ_SECONDS, default 20) on a corpus seeded with the shipped scenes, a saved learner
# state and the command-line lists (--grid, --seeds, --u, --tasks). Exits non-zero on any crash; the crashing input is kept in the build folder.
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
taskff=build/taskff targets=(fuzz_scene fuzz_state fuzz_cli)
if [ ! -x "$taskff" ]; then taskff=$bd/taskff targets+=(taskff); fi
cmake --build --preset "$preset" -j "$(nproc)" --target "${targets[@]}" > /dev/null
corpus=$bd/corpus
rm -rf "$corpus" && mkdir -p "$corpus/scene" "$corpus/state" "$corpus/cli"
cp scenes/*.json "$corpus/scene/"
# A real state: a short run, then the payload (first byte 0) and the sealed file (1).
rm -rf $bd/state_run
"$taskff" run scenes/fig5.json --out $bd/state_run --no-plots \
  --set tasks.count=3 --set 'heldout.at=[]' --set heldout.count=2 > /dev/null 2>&1
{ printf '\001'; cat $bd/state_run/learner_state.json; } > "$corpus/state/sealed"
{ printf '\000'; sed -e 's/^.*"payload"://' -e 's/}$//' $bd/state_run/learner_state.json; } > "$corpus/state/payload"
# The CLI lists: the first byte picks the parser (grid, seeds, numbers, tasks).
printf '\000learner.options.rho=1e-7,1e-6' > "$corpus/cli/grid"
printf '\000plant.stiffness=[160,200],180' > "$corpus/cli/grid_array"
printf '\0011-5,9' > "$corpus/cli/seeds"
printf '\00101,1' > "$corpus/cli/seeds_leading_zero"  # once aborted: a JSON parser's exception
printf '\0021,2,3,4,5,6,7,8,9,10,11,12' > "$corpus/cli/numbers"
printf '\0031.5,1.8,0.3;1.2,2.0,-0.4' > "$corpus/cli/tasks"
status=0
for target in scene state cli; do
  log=$bd/fuzz_$target.log
  if (cd "$bd" && ./fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
        -print_final_stats=1 "corpus/$target" > "fuzz_$target.log" 2>&1); then
    echo "fuzz_$target: no crash in ${seconds} s, $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') inputs"
  else
    echo "fuzz_$target: FAILED (see $log and the crash-* input in $bd/)"
    grep -E "ERROR|SUMMARY" "$log" | head -5
    status=1
  fi
done
exit $status
