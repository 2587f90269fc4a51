#!/usr/bin/env bash
# Installs the Debian 12 packages that taskff needs — only those missing, without
# prompting. Run as root or with sudo available. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config   # ninja: the presets' generator
  libmujoco-dev libmujoco-samples    # MuJoCo 2.2 and its tools (mujoco-compile)
  libeigen3-dev
  libosmesa6-dev libpng-dev          # off-screen rendering to PNG
  libgtest-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  gnuplot-nox                        # plots
  clang libclang-rt-14-dev           # libFuzzer targets (tools/fuzz.sh)
  clang-format                       # the formatting CI checks (.clang-format)
  parallel                           # GNU parallel: running a sweep's jobs.txt
  slurm-wlm munge                    # a one-node Slurm for the sweep test (label slurm)
  ccache                             # compiler cache: a rebuild recompiles only what changed
  pybind11-dev python3-dev python3-numpy python3-pytest   # the Python module (src/python)
  python3-scipy                      # taskff.stats is checked against scipy.stats.bootstrap
  python3-pandas                     # taskff.load_run, load_comparison, load_bench (DataFrames)
  python3-venv python3-pip python3-setuptools python3-wheel   # pip install . (pyproject.toml)
  python3-mypy python3-hypothesis    # the package's type check and property-based tests
  ffmpeg                             # video of motions (taskff render --video)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
