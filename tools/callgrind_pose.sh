#!/usr/bin/env bash
# Instructions per pose of one decoder, counted by callgrind (repeatable, unlike
# timings on a shared machine). Only the calls to vela::sample are counted.
#
#   tools/callgrind_pose.sh FILE.vela ISA VARIANT [MODE] [POSES]
#   VELA=build/prof/vela tools/callgrind_pose.sh clip.vela avx2 slerp180-poly7 sequential 2000
#
# Extra arguments for `vela bench` in $VELA_BENCH_ARGS (e.g. "--layout soa").
# ISA: scalar, sse2, sse41 or avx2 (valgrind cannot run AVX-512). Prints the
# instructions (Ir) per pose and per joint, then the functions they are spent in.
# A VELA_PROFILE=ON build (-g -fno-omit-frame-pointer) names them best.
set -euo pipefail
if [[ $# -lt 3 ]]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
file=$1 isa=$2 variant=$3 mode=${4:-sequential} poses=${5:-2000}
vela=${VELA:-build/dev/vela}
if [[ $isa == avx512 ]]; then
  echo "callgrind_pose.sh: valgrind cannot run AVX-512; use perf stat or the benchmark suite" >&2
  exit 2
fi
command -v valgrind >/dev/null || { echo "callgrind_pose.sh: valgrind not found" >&2; exit 2; }
[[ -x $vela ]] || { echo "callgrind_pose.sh: no vela tool at '$vela' (set VELA=path)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
VELA_ISA=$isa valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
  --toggle-collect='vela::sample(*' \
  "$vela" bench "$file" ${VELA_BENCH_ARGS:-} --isa "$isa" --variant "$variant" --mode "$mode" --poses "$poses" --json \
  >"$work/bench.json" 2>"$work/valgrind.log" || { cat "$work/valgrind.log" >&2; exit 1; }

python3 - "$work/bench.json" "$work/cg.out" "$isa" "$variant" "$mode" <<'PY'
import json, re, subprocess, sys
bench = json.load(open(sys.argv[1]))
r = bench["results"][0]
calls = r["warmup_poses"] + r["poses_per_repetition"] * r["repetitions"]
total = 0
for line in open(sys.argv[2]):
    m = re.match(r"(?:summary|totals):\s+(\d+)", line)
    if m:
        total = int(m.group(1))
joints = r["joints"]
print(f"{bench['clip']} ({joints} joints, {bench['codec']}), {sys.argv[3]} {sys.argv[4]} {sys.argv[5]}: "
      f"{total / calls:.0f} instructions per pose, {total / calls / joints:.1f} per joint ({calls} poses)")
# Self cost per function only: --auto=no drops the annotated source, whose "=>" call
# lines carry inclusive costs and would be counted twice.
annotate = subprocess.run(["callgrind_annotate", "--threshold=100", "--auto=no", sys.argv[2]],
                          capture_output=True, text=True).stdout
rows = []
for l in annotate.splitlines():
    m = re.match(r"\s*([\d,]+) \([^)]*\)\s+(.*)", l)
    if m and "PROGRAM TOTALS" not in l and "=>" not in m.group(2):
        rows.append((int(m.group(1).replace(",", "")), m.group(2)))
# Where the instructions go: the per-ISA kernels (arithmetic, loads, stores of every
# joint), the stale-lane search, the refresh loop, and the scalar segment decoding
# done when a track crosses a key (everything else).
groups = {"kernel sample (all joints)": 0, "kernel find_stale + frame_window": 0,
          "kernel cross_chained_keys (batched chain steps)": 0, "Context::State::prepare": 0,
          "key crossings: segment decode + other": 0}
for count, name in rows:
    if "simd::Kernels<" in name and ("::find_stale" in name or "::frame_window" in name):
        groups["kernel find_stale + frame_window"] += count
    elif "::cross_chained_keys" in name or "simd::impl::cross_lanes" in name:
        groups["kernel cross_chained_keys (batched chain steps)"] += count
    elif "simd::Kernels<" in name or "simd::impl::sample_blocks<" in name:
        groups["kernel sample (all joints)"] += count
    elif "Context::State::prepare" in name or "step_past_window_end" in name or "with_row_width" in name:
        groups["Context::State::prepare"] += count  # (and, from a SegmentTable, its row copies)
    else:
        groups["key crossings: segment decode + other"] += count
for key, count in groups.items():
    print(f"  {count / calls:8.0f} per pose  {count / calls / joints:6.1f} per joint  {key}")
print("  top functions:")
for count, name in sorted(rows, reverse=True)[:10]:
    print(f"  {count / calls:8.0f} per pose  {name[:110]}")
PY
