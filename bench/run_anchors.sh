#!/usr/bin/env bash
# The "Kernels in controllers" figures of docs/benchmarks.md, next to the tools
# a controller's author would otherwise use.
#
#   bench/run_anchors.sh [--work DIR] [--build DIR] [--reps N] [STAGE...]
#
# Stages (default: all, in this order):
#   anchors   copy ../shared/anchors to DIR/anchors (the anchors write into their
#             own folder, which is read-only; their code is never copied into the
#             project) and run the SymPy anchor, then the GiNaC one there
#   build     configure a build in --build (default DIR/build) with
#             -DBIPEDGEN_ANCHOR_DIR=DIR/anchors and build kernel_bench (-j1)
#   bench     kernel_bench, every kernel's passes interleaved in one run
#             (Google Benchmark random interleaving), medians and ratios
#   callgrind instructions per evaluation (valgrind --tool=callgrind, 10^4 evaluations)
#   summary   (part of bench) medians and ratios of DIR/kernel_bench.json again
#   compile   gcc -O2 compile time of core_left.cc and full_left.cc (emitted by
#             the build stage into --build's bench/include/bipedgen/bench_kernels)
#             against SymPy's emitted kernels, interleaved rounds, medians; and
#             the compiler's instruction counts under callgrind (repeatable)
# Needs (for this benchmark only, not in scripts/bootstrap): python3-sympy
# python3-numpy python3-mpmath libginac-dev valgrind (Debian packages).
# DIR defaults to /tmp/bipedgen-anchors: outside the repository.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shared=$(cd "$root/../shared" && pwd)
work=/tmp/bipedgen-anchors
build=""
reps=15
stages=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --work) work=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    -h|--help) sed -n 2,22p "$0"; exit 0 ;;
    *) stages+=("$1"); shift ;;
  esac
done
[[ ${#stages[@]} -eq 0 ]] && stages=(anchors build bench callgrind compile)
case "$work" in "$root"|"$root"/*) echo "run_anchors: --work must be outside the repository" >&2; exit 2 ;; esac
mkdir -p "$work"
work=$(cd "$work" && pwd)
build=${build:-$work/build}
anchors=$work/anchors
bench=$build/bench/kernel_bench
kernels=$build/bench/include/bipedgen/bench_kernels  # the benchmark's Core and Full (bench/CMakeLists.txt)

machine() {
  echo "# $(date -u +%FT%TZ) $(lscpu | sed -n 's/^Model name: *//p') x$(nproc), $(gcc --version | head -1)"
  echo "# load: $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min)"
}

stage_anchors() {
  rm -rf "$anchors"
  cp -r "$shared/anchors" "$anchors"
  chmod -R u+w "$anchors"
  machine | tee "$work/anchors.log"
  (cd "$anchors/sympy" && /usr/bin/python3 derive_biped.py) 2>&1 | tee -a "$work/anchors.log"
  bash "$anchors/ginac/run.sh" 2>&1 | tee -a "$work/anchors.log"
}

stage_build() {
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBIPEDGEN_BUILD_TESTS=OFF \
    -DBIPEDGEN_ANCHOR_DIR="$anchors" >/dev/null
  cmake --build "$build" -j1 --target kernel_bench
}

stage_bench() {
  local out=$work/kernel_bench.json
  machine | tee "$work/bench.log"
  "$bench" --benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true \
    --benchmark_report_aggregates_only=false --benchmark_format=console \
    --benchmark_out="$out" --benchmark_out_format=json >>"$work/bench.log"
  machine | tail -1 | tee -a "$work/bench.log"
  stage_summary
}

stage_summary() {  # medians and ratios of the last bench stage's passes
  /usr/bin/python3 - "$work/kernel_bench.json" <<'EOF' | tee -a "$work/bench.log"
import json, statistics, sys
runs = [b for b in json.load(open(sys.argv[1]))['benchmarks'] if b.get('run_type') == 'iteration']
ns = {}
for b in runs:  # ns_per_eval is stored in seconds (an inverted rate)
    ns.setdefault(b['run_name'].split('/')[0], []).append(b['ns_per_eval'] * 1e9)
med = {k: statistics.median(v) for k, v in ns.items()}
def ratio(a, b):
    return f'{med[a] / med[b]:.3f}' if a in med and b in med else '-'
print(f'{"kernel":22s} {"passes":>6s} {"median ns/eval":>15s} {"min":>8s} {"max":>8s} {"/SymPy":>8s} {"Eigen/this":>10s}')
for k in sorted(ns):
    ref = 'SymPyFull' if ('Full' in k or k in ('BalanceLeft', 'Tick')) else 'SymPyCore'
    eig = f'{med["EigenCoreLeft"] / med[k]:.2f}' if 'Core' in k and 'EigenCoreLeft' in med else '-'
    print(f'{k:22s} {len(ns[k]):6d} {med[k]:15.1f} {min(ns[k]):8.1f} {max(ns[k]):8.1f} {ratio(k, ref):>8s} {eig:>10s}')
print('Tick / BalanceLeft:', ratio('Tick', 'BalanceLeft'), ' (/SymPy of BalanceLeft and Tick: against SymPyFull)')
EOF
}

stage_callgrind() {
  local n=10000 log=$work/callgrind.log
  machine | tee "$log"
  ir() {  # total instructions of: kernel_bench --instructions $1 $2
    local f=$work/callgrind.$1.$2
    valgrind --tool=callgrind --callgrind-out-file="$f" "$bench" --instructions "$1" "$2" >/dev/null 2>&1
    sed -n 's/^totals: *//p' "$f" | cut -d' ' -f1
  }
  local base
  base=$(ir Null "$n")
  echo "valgrind --tool=callgrind $bench --instructions <kernel> $n, minus the same with Null" | tee -a "$log"
  for k in $("$bench" --list); do
    local t
    t=$(ir "$k" "$n")
    printf '%-22s %10.0f instructions per evaluation\n' "$k" "$(echo "($t - $base) / $n" | bc -l)" | tee -a "$log"
  done
}

stage_compile() {
  local rounds=5 log=$work/compile.log
  machine | tee "$log"
  # CPU seconds (user + sys) of the compiler: on a shared machine wall time
  # mostly measures the other builds.
  secs() { /usr/bin/time -f '%U %S' -o "$work/time.txt" "$@" >/dev/null; awk '{printf "%.2f", $1 + $2}' "$work/time.txt"; }
  declare -A times
  [[ -f $kernels/core_left.cc ]] || { echo "run_anchors: no $kernels/core_left.cc: run the build stage first" >&2; exit 2; }
  local jobs=(
    "core_left.cc|g++ -O2 -std=c++17 -c $kernels/core_left.cc -o /dev/null"
    "kernel_core.reference.c|gcc -O2 -c $shared/anchors/sympy/kernel_core.reference.c -o /dev/null"
    "full_left.cc|g++ -O2 -std=c++17 -c $kernels/full_left.cc -o /dev/null"
  )
  [[ -f $anchors/sympy/out/kernel_full.c ]] &&
    jobs+=("sympy kernel_full.c|gcc -O2 -c $anchors/sympy/out/kernel_full.c -o /dev/null")
  for ((r = 0; r < rounds; r++)); do
    for j in "${jobs[@]}"; do
      times[${j%%|*}]+="$(secs ${j#*|}) "
    done
  done
  for j in "${jobs[@]}"; do
    local name=${j%%|*}
    printf '%-26s median %s s CPU of %s  (%s)\n' "$name" \
      "$(echo "${times[$name]}" | tr ' ' '\n' | grep . | sort -n | sed -n "$((rounds / 2 + 1))p")" \
      "${times[$name]}" "${j#*|}" | tee -a "$log"
  done
  # The compiler's instructions (valgrind --tool=callgrind over the driver,
  # cc1/cc1plus and as): the same count whatever else the machine runs.
  local cg=$work/compile-callgrind
  for j in "${jobs[@]}"; do
    rm -rf "$cg" && mkdir -p "$cg"
    valgrind --tool=callgrind --trace-children=yes --callgrind-out-file="$cg/out.%p" ${j#*|} 2>/dev/null
    printf '%-26s %s compiler instructions\n' "${j%%|*}" \
      "$(cat "$cg"/out.* | awk '/^summary:/ {n += $2} END {printf "%.0f", n}')" | tee -a "$log"
  done
  if [[ -f $anchors/ginac/out/kernel_ginac.c ]]; then
    printf '%-26s %s s CPU (one round)\n' "ginac kernel_ginac.c" \
      "$(secs gcc -O2 -c "$anchors/ginac/out/kernel_ginac.c" -o /dev/null)" | tee -a "$log"
  fi
  machine | tail -1 | tee -a "$log"
}

for s in "${stages[@]}"; do
  echo "== $s" >&2
  "stage_$s"
done
