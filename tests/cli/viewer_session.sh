#!/usr/bin/env bash
# `cagelab view S.cagelab` opens a session: it runs frames, saves the window, and the canvas shows the
# character where an otherwise identical session with nothing drawn shows the background. A bad
# session fails with one line naming it; an autosave offered at start survives a run that did not
# answer the offer.
# Args: $1 cagelab, $2 tests/data, $3 shared data, $4 assets. Exit 77 = skipped (no display).
set -u
exe=$1
data=$(cd "$2" && pwd)
assets=$(cd "$4" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export XDG_CONFIG_HOME=$tmp/config XDG_STATE_HOME=$tmp/state

# A session of the bundled scene with one cage vertex moved, and a copy that draws nothing.
python3 - "$assets" "$tmp" <<'PY'
import json, sys
assets, tmp = sys.argv[1], sys.argv[2]
pose = [[float(t) for t in l.split()[1:4]] for l in open(assets + "/cage.obj") if l.startswith("v ")]
pose[0][1] += 0.05
s = {"cagelab_session": 1, "character": {"path": assets + "/character.obj"}, "cage": {"path": assets + "/cage.obj"},
     "coords": "mvc", "cage_vertex_count": len(pose), "pose": pose}
json.dump(s, open(tmp + "/work.cagelab", "w"), indent=1)
s["view"] = {"draw_character": False, "draw_cage": False, "draw_handles": False}
json.dump(s, open(tmp + "/empty.cagelab", "w"), indent=1)
PY

run() {  # run <session> <png>
  "$exe" view "$1" --quit-after-frames 3 --screenshot "$2" --window-size 1280x800 >"$tmp/out" 2>&1
}
run "$tmp/work.cagelab" "$tmp/work.png"
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then echo "skipped: no display ($(cat "$tmp/out"))"; exit 77; fi
cat "$tmp/out"
[ $rc -eq 0 ] || { echo "cagelab view work.cagelab exited with $rc"; exit 1; }
run "$tmp/empty.cagelab" "$tmp/empty.png" || { cat "$tmp/out"; echo "cagelab view empty.cagelab failed"; exit 1; }
differ=0
for xy in "700 400" "690 360" "720 440"; do
  a=$(python3 "$here/png_info.py" "$tmp/work.png" --pixel $xy) || exit 1
  b=$(python3 "$here/png_info.py" "$tmp/empty.png" --pixel $xy) || exit 1
  echo "pixel $xy: session $a, nothing drawn $b"
  [ "$a" != "$b" ] && differ=$((differ + 1))
done
[ $differ -ge 2 ] || { echo "the session's character is not on the canvas"; exit 1; }

# The bare command opens a session too.
"$exe" "$tmp/work.cagelab" --quit-after-frames 2 --hidden >"$tmp/out" 2>&1 || { cat "$tmp/out"; echo "cagelab S.cagelab failed"; exit 1; }

# A bad session: exit 1, its name in the message.
"$exe" view "$data/bad/session_pose_fewer_rows.cagelab" --quit-after-frames 2 --hidden >"$tmp/out" 2>&1
rc=$?
cat "$tmp/out"
[ $rc -eq 1 ] || { echo "a bad session exited with $rc"; exit 1; }
grep -q "session_pose_fewer_rows.cagelab" "$tmp/out" || { echo "the message does not name the session"; exit 1; }

# An autosave from an unclean exit is offered, and kept while the offer is not answered.
mkdir -p "$tmp/state/cagelab"
cp "$tmp/work.cagelab" "$tmp/state/cagelab/autosave.cagelab"
"$exe" --quit-after-frames 2 --hidden >"$tmp/out" 2>&1 || { cat "$tmp/out"; echo "cagelab with an autosave failed"; exit 1; }
[ -f "$tmp/state/cagelab/autosave.cagelab" ] || { echo "an unanswered autosave was deleted"; exit 1; }
exit 0
