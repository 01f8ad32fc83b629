#!/usr/bin/env bash
# Fails, listing the files, when a C++ file of the project is not formatted as .clang-format says
# (`clang-format -i FILE` formats one). third_party/ is left as its authors wrote it.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format > /dev/null || { echo "check_format: clang-format is not installed" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.h' '*.cpp' '*.hpp' | grep -v '^third_party/')
# One clang-format per batch of files, on every core; it names each file that differs.
bad="$(printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 32 clang-format --dry-run 2>&1 |
  sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: \(warning\|error\): code should be clang-formatted.*/\1/p' | sort -u)"
if [ -n "$bad" ]; then
  echo "check_format: $(wc -l <<< "$bad") file(s) differ from .clang-format (run clang-format -i on them):" >&2
  sed 's/^/  /' <<< "$bad" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
