#!/usr/bin/env bash
# Makes the stored baselines of a bench protocol again (docs/bench.md): runs every baseline
# learner of every arm of the protocol (`taskff bench --store`, resumable: run it again after
# a stop) into out/bench_baselines_<protocol>/, then copies their runs beside the protocol
# (docs/results/bench/<protocol>/<arm>/) with baseline.json, which records the commit and
# this command.
#   bash tools/bench_baselines.sh PROTOCOL [taskff bench flags, e.g. --jobs 2]
set -euo pipefail
cd "$(dirname "$0")/.."
protocol=${1:?usage: tools/bench_baselines.sh PROTOCOL [taskff bench flags]}
shift
commit=$(git rev-parse --short HEAD 2> /dev/null || echo "an unknown commit")
if [ -n "$(git status --porcelain -- src learners models scenes 2> /dev/null)" ]; then
  commit="$commit with uncommitted changes"
fi
bash tools/configure.sh default > /dev/null
cmake --build --preset default -j "$(nproc)" --target taskff > /dev/null
./build/taskff bench --protocol "$protocol" --store --out "out/bench_baselines_$protocol" \
  --provenance "taskff $commit: bash tools/bench_baselines.sh $protocol $*" "$@"
