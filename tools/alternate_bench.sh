#!/usr/bin/env bash
# Runs vela_bench builds in turn, ROUNDS rounds of 5 repetitions each, and prints for
# every benchmark the fastest time of each build (CPU time; the crowd's, real time) and
# the ratio last/first, so that two builds are compared in one stretch of a shared
# machine's time.
#
#   tools/alternate_bench.sh FILTER ROUNDS BENCH_BINARY...
#   tools/alternate_bench.sh '^playback/sequential_table/13_07/' 3 old/bench/vela_bench build/perf/bench/vela_bench
#
# The shared clips are read from $VELA_DATA_DIR (default ../shared/data). Each run has
# address-space randomization turned off (setarch -R, where present): with it on, a
# build's fastest runs on the Intel Xeon once moved by 30–50 % from one stretch of time
# to the next, and with it off six runs in a row agreed to ~4 % (bench/HISTORY.md; the
# host's load changes too, so alternate builds and keep the fastest round either way).
set -euo pipefail
norandom=()
if setarch -R true 2>/dev/null; then
  norandom=(setarch -R)
else
  echo "alternate_bench.sh: setarch -R not available: runs keep address randomization (noisier)" >&2
fi
if [[ $# -lt 3 ]]; then
  sed -n '2,8p' "$0" >&2
  exit 2
fi
filter=$1 rounds=$2
shift 2
data=${VELA_DATA_DIR:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for round in $(seq "$rounds"); do
  i=0
  for bench in "$@"; do
    # (JSON, not CSV: Google Benchmark's CSV reporter aborts when a later benchmark has a
    # counter the first did not, as the crowd's and the playback ones do.)
    VELA_DATA_DIR=$data ${norandom[@]+"${norandom[@]}"} "$bench" --benchmark_filter="$filter" --benchmark_min_time=0.05 \
      --benchmark_repetitions=5 --benchmark_format=json >"$out/$i.$round.json" 2>/dev/null || true
    i=$((i + 1))
  done
done
python3 - "$out" "$#" <<'PY'
import collections, glob, json, math, sys
folder, builds = sys.argv[1], int(sys.argv[2])
fastest = []
for b in range(builds):
    best = collections.defaultdict(lambda: math.inf)
    for path in sorted(glob.glob(f"{folder}/{b}.*.json")):
        try:
            runs = json.load(open(path))["benchmarks"]
        except (ValueError, KeyError):
            continue  # (a run that failed: its benchmarks are missing from this round)
        for run in runs:
            if run.get("run_type") == "aggregate":
                continue
            # The crowd's benchmarks time real time (UseRealTime), the others CPU time.
            key = "real_time" if run["name"].endswith("/real_time") else "cpu_time"
            best[run["name"]] = min(best[run["name"]], float(run[key]))  # in the run's time unit
    fastest.append(best)
for name in fastest[0]:
    times = [f.get(name, math.nan) for f in fastest]
    print(f"{name:90s} " + " ".join(f"{t:10.1f}" for t in times) + f"  ratio {times[-1] / times[0]:.3f}")
PY
