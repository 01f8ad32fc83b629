#!/usr/bin/env bash
# `cagelab` alone opens the default scene, binds it, runs frames and saves the whole window.
# Args: $1 cagelab, $2 tests/data, $3 shared data, $4 assets. Exit 77 = skipped (no display).
set -u
exe=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export XDG_CONFIG_HOME=$tmp/config XDG_STATE_HOME=$tmp/state
"$exe" --quit-after-frames 4 --screenshot "$tmp/window.png" --window-size 1280x800 >"$tmp/out" 2>&1
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then echo "skipped: no display ($(cat "$tmp/out"))"; exit 77; fi
cat "$tmp/out"
[ $rc -eq 0 ] || { echo "cagelab exited with $rc"; exit 1; }
size=$(python3 "$here/png_info.py" "$tmp/window.png") || exit 1
echo "window.png: $size"
read -r w h <<<"$size"
[ "$w" -ge 1280 ] && [ "$h" -ge 800 ] || { echo "unexpected window size $size"; exit 1; }
# Layout and settings went to the config folder, not the working directory.
[ -f "$tmp/config/cagelab/imgui.ini" ] || { echo "no imgui.ini in the config folder"; exit 1; }
[ -f "$tmp/config/cagelab/settings.json" ] || { echo "no settings.json in the config folder"; exit 1; }
[ ! -e imgui.ini ] || { echo "imgui.ini written to the working directory"; exit 1; }
exit 0
