#!/usr/bin/env bash
# Builds every fuzz target and runs each for a short time (FUZZ_SECONDS, default 30) so the
# suite keeps them alive. Seeds come from fuzz/seeds/<target>/ when present (copied from the
# test data, see seeds/README.md); the working corpus goes to fuzz/corpus/<target>/
# (git-ignored). Any crash, oracle failure, timeout (FUZZ_TIMEOUT s per input, default 60),
# or allocation above FUZZ_MALLOC_MB (default 1024: an allocation sized by an unchecked count)
# fails the run. FUZZ_TARGETS="a b" runs only those. Targets in FUZZ_LENIENT_TARGETS (default
# "psm_stack": the PSM's assembly still refuses some valid stacks with a typed mesh-check error,
# the known limit of the README) run with DELONE_FUZZ_LENIENT=1, which fails only on panics and
# wrong results; FUZZ_LENIENT_TARGETS="" runs every target strictly.
# FUZZ_SKIP_TARGETS="a b" leaves targets out (default: none). FUZZ_JOBS targets run at once
# (default: the number of CPUs). Longer runs: see fuzz/README.md.
set -euo pipefail
cd "$(dirname "$0")"
secs="${FUZZ_SECONDS:-30}"
timeout="${FUZZ_TIMEOUT:-60}"
malloc_mb="${FUZZ_MALLOC_MB:-1024}"
lenient_targets=" ${FUZZ_LENIENT_TARGETS-psm_stack} "
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    echo "installing the nightly toolchain (cargo-fuzz needs it for the sanitizer flags)"
    rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi
targets="${FUZZ_TARGETS:-$(cargo fuzz list)}"
# 16 codegen units instead of cargo-fuzz's default of 1: the cold instrumented build of the
# library and its dependencies (faer, nalgebra, dicom) is several times faster on 2 cores, at a
# small cost in executions per second. `fuzz run` below gets the same flags, so it reuses this
# build instead of starting another.
build_flags=(-O -a --codegen-units 16)
cargo +nightly fuzz build "${build_flags[@]}"
skip_targets=" ${FUZZ_SKIP_TARGETS-} "
# FUZZ_JOBS targets run at the same time (default: the number of CPUs). Each libFuzzer process
# uses one core, and the tests are over by now, so on the 2-core CI machine two at a time halve
# the wall time without shortening any target's run. Each target writes its own log; the logs
# are printed in the order of the targets, and the first failure (in that order) fails the run.
jobs="${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 1)}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "FUZZ_JOBS must be a positive integer, not '$jobs'"; exit 2; }
# Runs target $1, its log in corpus/$1.log, its exit status in corpus/$1.status.
run_target() {
    local t="$1"
    local seeds=() lenient=()
    if [ -d "seeds/$t" ]; then seeds=("seeds/$t"); fi
    if [[ "$lenient_targets" == *" $t "* ]]; then lenient=(DELONE_FUZZ_LENIENT=1); fi
    local status=0
    env ${lenient[@]+"${lenient[@]}"} cargo +nightly fuzz run "${build_flags[@]}" "$t" "corpus/$t" ${seeds[@]+"${seeds[@]}"} -- \
        -max_total_time="$secs" -timeout="$timeout" -rss_limit_mb=4096 \
        -malloc_limit_mb="$malloc_mb" -max_len=65536 -print_final_stats=1 \
        >"corpus/$t.log" 2>&1 || status=$?
    echo "$status" >"corpus/$t.status"
}
run=()
for t in $targets; do
    if [[ "$skip_targets" == *" $t "* ]]; then
        echo "fuzz: $t SKIPPED (FUZZ_SKIP_TARGETS)"
        continue
    fi
    mkdir -p "corpus/$t"
    rm -f "corpus/$t.status"
    run+=("$t")
done
echo "fuzz: ${#run[@]} targets, ${secs}s each, $jobs at a time"
for t in "${run[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    run_target "$t" &
done
wait
for t in "${run[@]}"; do
    lenient=""
    if [[ "$lenient_targets" == *" $t "* ]]; then lenient=" (DELONE_FUZZ_LENIENT=1)"; fi
    echo "fuzz: $t for ${secs}s$lenient"
    log="corpus/$t.log"
    grep -E "^stat::number_of_executed_units" "$log" || true
    status="$(cat "corpus/$t.status" 2>/dev/null || echo missing)"
    if [ "$status" != 0 ]; then
        tail -n 40 "$log"
        echo "fuzz target $t failed (exit $status); the input is in fuzz/artifacts/$t/"
        exit 1
    fi
done
echo "fuzz: all targets ran"
