#!/usr/bin/env bash
# Makes `python3 -m taskff` and `import taskff` work from any folder with no PYTHONPATH: lists
# the built package's folder (build/python) in a path file, taskff.pth, in the interpreter's
# per-user site folder (what `pip install --user -e` would write; Debian's pip refuses
# per-user installs). Only that one file is written; removing it undoes this. The interpreter
# is the one the module is built for (python.cmake: Debian's /usr/bin/python3 unless
# configured otherwise); PYTHONUSERBASE moves its site folder, as Python's own docs say.
#   bash tools/python_site.sh [BUILD_PYTHON_DIR]   (default: build/python of this tree)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
package=$(cd "${1:-$root/build/python}" && pwd)
if ! compgen -G "$package/taskff/_taskff*.so" > /dev/null; then
  echo "tools/python_site.sh: no built module in $package/taskff (cmake --build --preset default --target taskff_python)" >&2
  exit 1
fi
python=/usr/bin/python3
[ -x "$python" ] || python=$(command -v python3)
if [ "$("$python" -c 'import site; print(int(bool(site.ENABLE_USER_SITE)))')" != 1 ]; then
  echo "taskff: $python has no per-user site folder: use PYTHONPATH=$package python3 -m taskff"
  exit 0
fi
# Another python3 first on PATH (pyenv, conda) lacks Debian's numpy: say which to use.
other=$(command -v python3 || true)
if [ -n "$other" ] && [ "$("$other" -c 'import sys; print(sys.base_prefix)' 2> /dev/null)" != \
  "$("$python" -c 'import sys; print(sys.base_prefix)')" ]; then
  echo "taskff: note: python3 on PATH is $other, not $python, which the module is built for: run $python -m taskff"
fi
site_dir=$("$python" -m site --user-site)
pth="$site_dir/taskff.pth"
before=""
[ -f "$pth" ] && before=$(head -n 1 "$pth")
if [ "$before" = "$package" ]; then
  echo "taskff: python3 -m taskff runs the package in $package ($pth)"
  exit 0
fi
mkdir -p "$site_dir"
printf '%s\n' "$package" > "$pth.tmp.$$"
mv "$pth.tmp.$$" "$pth"
echo "taskff: python3 -m taskff now runs the package in $package from any folder ($pth${before:+; it named $before before}; remove that file to undo)"
