#!/usr/bin/env bash
# Runs every libFuzzer target for a while and reports what it found.
#
#   usage: fuzz/run.sh BUILD_DIR SECONDS
#
# BUILD_DIR is configured (clang++, -DVELA_BUILD_FUZZ=ON) if it is not already, and
# the targets are built in it. Each target's seed corpus BUILD_DIR/corpus-<target>
# gets small shared clips (from $VELA_DATA_DIR, default ../shared/data) and every
# file of tests/fuzz_regressions/<target>/; the corpus is kept between runs. Each
# target then fuzzes for SECONDS in total (restarted after a finding, at most
# MAX_RUNS times). Every finding (crash, leak, timeout, out-of-memory) with a new
# cause is copied to tests/fuzz_regressions/<target>/ with a .note holding the
# sanitizer report, so that tests/test_fuzz_regressions.cpp replays it; the
# count printed per target is of distinct causes. Exit status: 0 when no target
# found anything, 1 otherwise, 2 for a usage or build problem.
set -euo pipefail

# Targets to run, each built from fuzz/<target>.cpp (keep in step with
# VELA_FUZZ_TARGETS in fuzz/CMakeLists.txt). A target may have a seed_<target>
# function below (without one it starts from its regression files only) and a
# libFuzzer dictionary fuzz/<target>.dict.
TARGETS=(fuzz_acl_sjson fuzz_bvh fuzz_vela_loader)
MAX_RUNS=${MAX_RUNS:-5}

if [[ $# -ne 2 || ! $2 =~ ^[0-9]+$ ]]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=$(realpath -m "$1")
SECONDS_PER_TARGET=$2
DATA=${VELA_DATA_DIR:-$ROOT/../shared/data}
REGRESSIONS=$ROOT/tests/fuzz_regressions

# ---- seeds ---------------------------------------------------------------------
have_data() {
  if [[ -d $DATA/$1 ]]; then return 0; fi
  echo "warning: no shared data at $DATA/$1: seeding from regression files only" >&2
  return 1
}

seed_fuzz_acl_sjson() {
  local corpus=$1 clip
  have_data acl || return 0
  # 1, 2 and 4-10 sample clips (ACL clips over -max_len are cut by libFuzzer), the
  # format reference, track lists (rejected) and the head of a long clip.
  for clip in 121_10 90_10 81_16 82_01 82_18 102_09 103_01 76_07 93_01 93_01_zero_range_extent \
    format_reference track_list_float1f track_list_vector4f no_output_transform_tracks; do
    [[ -f $DATA/acl/$clip.acl.sjson ]] && cp "$DATA/acl/$clip.acl.sjson" "$corpus/$clip.acl.sjson"
  done
  [[ -f $DATA/acl/104_30.acl.sjson ]] && head -c 12000 "$DATA/acl/104_30.acl.sjson" >"$corpus/head_104_30.acl.sjson"
  return 0
}

seed_fuzz_bvh() {
  local corpus=$1 file name
  have_data bvh || return 0
  for file in "$DATA"/bvh/*.bvh; do
    name=$(basename "$file" .bvh)
    # The whole hierarchy and the first 3 frames (a valid clip), and a raw cut head.
    awk 'done { exit } /^Frames:/ { print "Frames: 3"; next }
         seen_time && frames++ >= 3 { done = 1; next }
         { print } /^Frame Time:/ { seen_time = 1 }' "$file" >"$corpus/${name}_3_frames.bvh"
    head -c 6000 "$file" >"$corpus/${name}_head.bvh"
  done
}

# ---- one target ----------------------------------------------------------------
# The line that identifies a finding's cause (sanitizer summary, or libFuzzer's
# verdict for deadly signals, timeouts and out-of-memory).
finding_key() {
  grep -m1 -E '^SUMMARY: ' "$1" || grep -m1 -E '^==[0-9]+== ERROR: libFuzzer' "$1" | sed 's/^==[0-9]*==//' ||
    echo "unknown finding"
}

# Copies each artifact of `artifacts` to the target's regression folder with a
# note, unless its cause (finding_key) was already saved in this invocation; drops
# the artifact from the corpus (a crashing seed would stop every restart at once).
# Prints the number of new causes.
save_findings() {
  local target=$1 artifacts=$2 log=$3 corpus=$4 count=0 file name key seed
  mkdir -p "$REGRESSIONS/$target"
  for file in "$artifacts"/*; do
    [[ -f $file ]] || continue
    name=$(basename "$file")
    if [[ $name == slow-unit-* ]]; then  # slow but within -timeout: not a finding
      rm -f "$file"
      continue
    fi
    for seed in "$corpus"/*; do
      if cmp -s "$seed" "$file"; then rm -f "$seed"; fi
    done
    key="$target: $(finding_key "$log")"
    if grep -qxF "$key" "$BUILD/findings.txt" 2>/dev/null; then
      rm -f "$file"
      continue
    fi
    echo "$key" >>"$BUILD/findings.txt"
    cp "$file" "$REGRESSIONS/$target/$name"
    {
      echo "Found by fuzz/run.sh ($target) on $(date -u +%Y-%m-%dT%H:%M:%SZ), $(wc -c <"$file") bytes."
      echo "Replay: $BUILD/fuzz/$target $REGRESSIONS/$target/$name"
      echo
      grep -E '^(==[0-9]+==|    #[0-9]+ |SUMMARY|.*runtime error|fuzz_|terminate called|  what\(\)|.*deadly signal|.*out-of-memory|.*timeout)' "$log" | head -60 || true
    } >"$REGRESSIONS/$target/$name.note"
    rm -f "$file"
    count=$((count + 1))
  done
  echo "$count"
}

# Fuzzes `target` for SECONDS_PER_TARGET in total; prints "<executions> <findings>".
fuzz_target() {
  local target=$1 binary=$BUILD/fuzz/$1 corpus=$BUILD/corpus-$1 artifacts=$BUILD/artifacts-$1
  local executions=0 findings=0 runs=0 start=$SECONDS left status found
  mkdir -p "$corpus" "$artifacts"
  if declare -F "seed_$target" >/dev/null; then "seed_$target" "$corpus"; fi
  if [[ -d $REGRESSIONS/$target ]]; then
    find "$REGRESSIONS/$target" -maxdepth 1 -type f ! -name '*.note' ! -name '*.md' -exec cp {} "$corpus/" \;
  fi
  while ((runs < MAX_RUNS)); do
    left=$((SECONDS_PER_TARGET - (SECONDS - start)))
    ((left > 0)) || break
    runs=$((runs + 1))
    local log=$BUILD/fuzz-$target-$runs.log
    status=0
    local options=()
    if [[ -f $ROOT/fuzz/$target.dict ]]; then options+=(-dict="$ROOT/fuzz/$target.dict"); fi
    "$binary" "${options[@]}" -max_total_time="$left" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1 || status=$?
    executions=$((executions + $(awk '/stat::number_of_executed_units/ { n = $2 } END { print n + 0 }' "$log")))
    found=$(save_findings "$target" "$artifacts" "$log" "$corpus")
    findings=$((findings + found))
    if ((status != 0)) && ! grep -q "$target: " "$BUILD/findings.txt" 2>/dev/null; then
      echo "$target: libFuzzer exited with $status and left no artifact; see $log" >&2
      findings=$((findings + 1))
      break
    fi
    ((status != 0)) || break  # ran out of time without a finding
  done
  echo "$executions $findings"
}

# ---- main ----------------------------------------------------------------------
if [[ ! -f $BUILD/CMakeCache.txt ]]; then
  CXX=${CXX:-clang++} cmake -S "$ROOT" -B "$BUILD" -DVELA_BUILD_FUZZ=ON -DVELA_BUILD_TESTS=OFF \
    -DVELA_BUILD_BENCH=OFF >/dev/null || exit 2
fi
cmake --build "$BUILD" -j2 --target "${TARGETS[@]}" >/dev/null || {
  echo "build failed: run cmake --build $BUILD --target ${TARGETS[*]}" >&2
  exit 2
}

total_findings=0
rm -f "$BUILD/findings.txt"
for target in "${TARGETS[@]}"; do
  read -r executions findings < <(fuzz_target "$target")
  printf '%-20s %12d executions in %ss, %d finding(s)\n' "$target" "$executions" "$SECONDS_PER_TARGET" \
    "$findings"
  ((findings == 0)) || echo "  -> saved to tests/fuzz_regressions/$target/ (see the .note files)"
  total_findings=$((total_findings + findings))
done
((total_findings == 0))
