#!/usr/bin/env bash
# Builds the libFuzzer targets of the core readers with clang (ASan + UBSan) into <repo>/build-fuzz
# and runs each for SECONDS seconds (default 10), seeded from a copy of tests/data.
#
#   tests/fuzz/run.sh [SECONDS] [TARGET...]
#
# TARGET is one of obj off ply weights animation session camera scene (default: all). The session target
# includes app/io/session_file.cpp and the camera target render/camera.cpp, which need nlohmann-json (and
# GLM) and the core only; the scene target includes the FBX and Collada readers of app/io (zlib, pugixml).
# Exits 0 when every target ran its time without a crash, 1 when one crashed (the reproducer path is
# printed), 2 on a build error.
# Environment: CXX (default clang++-14 or clang++), FUZZ_JOBS (parallel builds and runs, default 2),
# FUZZ_BUILD_DIR (default <repo>/build-fuzz).
set -u

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
seconds="${1:-10}"
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(obj off ply weights animation session camera scene)
jobs="${FUZZ_JOBS:-2}"
build="${FUZZ_BUILD_DIR:-$repo/build-fuzz}"

case "$seconds" in
  '' | *[!0-9]*) echo "usage: $0 [SECONDS] [obj|off|ply|weights|animation|session|camera|scene ...]" >&2; exit 2 ;;
esac
for t in "${targets[@]}"; do
  [ -f "$here/fuzz_read_$t.cpp" ] || { echo "fuzz: unknown target '$t'" >&2; exit 2; }
done

if [ -z "${CXX:-}" ]; then
  if command -v clang++-14 > /dev/null; then CXX=clang++-14; else CXX=clang++; fi
fi
command -v "$CXX" > /dev/null || { echo "fuzz: $CXX not found" >&2; exit 2; }

mkdir -p "$build/logs" "$build/artifacts"
work="$(mktemp -d "${TMPDIR:-/tmp}/cagelab-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# ---- build (skipped when the binary is newer than its source and every header it includes) ----
export CXX build repo here
build_one() {
  local t="$1" src="$here/fuzz_read_$1.cpp" bin="$build/fuzz_read_$1"
  if [ -x "$bin" ] && [ -f "$bin.d" ]; then
    # Up to date when nothing the last build read (its -MMD list) nor this script is newer.
    local deps
    mapfile -t deps < <(sed -e 's/^[^:]*://' -e 's/\\$//' "$bin.d" | tr -s ' ' '\n' | grep -v '^$')
    local newer
    if newer="$(find "$src" "${deps[@]}" "$here/run.sh" -newer "$bin" -print -quit 2> /dev/null)" &&
        [ -z "$newer" ]; then
      return 0
    fi
  fi
  local libs=() extra=()
  [ "$t" = session ] && extra=(-I "$repo" -DCAGELAB_TEST_DATA="\"$repo/tests/data\"")
  [ "$t" = camera ] && extra=(-I "$repo")
  [ "$t" = scene ] && extra=(-I "$repo") && libs=(-lz -lpugixml)
  if ! "$CXX" -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
      -Wall -Wextra -I "$repo/core/include" -I /usr/include/eigen3 \
      -MMD -MF "$bin.d" "$src" "${extra[@]}" -o "$bin.tmp" "${libs[@]}" > "$build/logs/build_$t.log" 2>&1; then
    echo "fuzz: building fuzz_read_$t failed:" >&2
    cat "$build/logs/build_$t.log" >&2
    rm -f "$bin.tmp"
    return 1
  fi
  mv "$bin.tmp" "$bin"
}
export -f build_one
if ! printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'build_one "$@"' _ {}; then
  exit 2
fi

# ---- seed corpora (copies; libFuzzer adds its finds to these temporary folders only) ----
seed() {  # seed <target> <file>...
  local dir="$work/corpus/$1"
  shift
  mkdir -p "$dir"
  for f in "$@"; do
    [ -f "$f" ] && cp "$f" "$dir/"
  done
  return 0
}
data="$repo/tests/data"
shopt -s nullglob
seed obj "$data"/*.obj "$data"/compare/*.obj "$data"/bad/*.obj "$repo"/assets/cage.obj
seed off "$data"/*.off "$data"/bad/*.off
seed ply "$data"/*.ply "$data"/bad/*.ply
seed weights "$data"/bad/weights_*.txt "$data"/bad/fuzz_weights_*
seed animation "$data"/bad/anim_*.txt "$data"/bad/fuzz_animation_* "$data"/anim/*.txt
seed session "$data"/*.cagelab "$data"/bad/session_*.cagelab "$data"/bad/fuzz_session_*
seed camera "$data"/bad/camera_*.json "$data"/bad/fuzz_camera_*
seed scene "$data"/bad/fuzz_scene_*
# Valid inputs the test data has no file for: weights for 4 vertices in a tetrahedron cage (mean value,
# Green with 4 face columns, sparse) and an animation of that cage.
printf '1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n' > "$work/corpus/weights/seed_dense.txt"
printf '1 0 0 0 0.1 0 0 0\n0 1 0 0 0 0.1 0 0\n0 0 1 0 0 0 0.1 0\n0 0 0 1 0 0 0 0.1\n' \
  > "$work/corpus/weights/seed_green.txt"
printf '0 0 1\n1 1 1\n2 2 0.5\n3 2 0.5\n3 3 1\n' > "$work/corpus/weights/seed_sparse.txt"
{
  printf 'k 0\nk 1.5\n'
  for k in 0 1; do for c in 0 1 2 3; do printf 'c %d 0.%d -0.25 1e-3\n' "$k" "$c"; done; done
} > "$work/corpus/animation/seed_tetra.txt"
printf '{"cagelab_camera": 1, "target": [0.5, -1, 2e-3], "distance": 3.25, "rotation": [0.9, 0.1, -0.3, 0.2],\n "fov_y_degrees": 35}\n' \
  > "$work/corpus/camera/seed_camera.json"
# A triangle and a quad as an ASCII FBX geometry and as a Collada mesh.
printf '; FBX 7.4.0 project file\nObjects:  {\n\tGeometry: 1000, "Geometry::quad", "Mesh" {\n\t\tVertices: *15 {\n\t\t\ta: 0,0,0,1,0,0,1,1,0,0,1,0,0.5,0.5,1\n\t\t}\n\t\tPolygonVertexIndex: *7 {\n\t\t\ta: 0,1,2,-4,0,1,-5\n\t\t}\n\t}\n}\n' \
  > "$work/corpus/scene/seed.fbx"
printf '<?xml version="1.0"?>\n<COLLADA><library_geometries><geometry id="g"><mesh>\n<source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array></source>\n<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>\n<polylist count="2"><input semantic="VERTEX" source="#v" offset="0"/><vcount>3 3</vcount><p>0 1 2 0 2 3</p></polylist>\n</mesh></geometry></library_geometries></COLLADA>\n' \
  > "$work/corpus/scene/seed.dae"

# ---- run ----
export seconds work
run_one() {
  local t="$1" bin="$build/fuzz_read_$1" art="$build/artifacts/$1/"
  mkdir -p "$art"
  local dict=()
  [ -f "$here/$t.dict" ] && dict=(-dict="$here/$t.dict")
  if "$bin" "$work/corpus/$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=25 \
      -print_final_stats=1 -artifact_prefix="$art" "${dict[@]}" > "$build/logs/run_$t.log" 2>&1; then
    echo "fuzz: $t: ok ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/logs/run_$t.log" | grep -o '[0-9]*$') runs in ${seconds}s)"
    return 0
  fi
  echo "fuzz: $t: FAILED; log: $build/logs/run_$t.log" >&2
  grep -E 'ERROR: |runtime error:|SUMMARY:' "$build/logs/run_$t.log" | head -5 >&2
  grep -o 'Test unit written to .*' "$build/logs/run_$t.log" | sed 's/^Test unit written to /fuzz: reproducer: /' >&2
  echo "fuzz: replay with: $bin <reproducer>" >&2
  return 1
}
export -f run_one
if printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {}; then
  exit 0
fi
exit 1
