#!/usr/bin/env bash
# Configures a CMake preset (tools/configure.sh PRESET, default "default"). A build
# folder that an older checkout configured with another generator (the presets used Unix
# Makefiles before they used Ninja) has its CMake cache cleared first, which CMake would
# otherwise refuse; what the folder holds besides the cache and CMakeFiles/ stays.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-default}
dir=build-$preset
if [ "$preset" = default ]; then dir=build; fi
if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
  echo "configure: $dir/ was configured with another generator; clearing its CMake cache"
  rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
fi
cmake --preset "$preset"
