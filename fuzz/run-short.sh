#!/usr/bin/env bash
# Builds every fuzz target and runs each for a short time (FUZZ_SECONDS, default 30) so the
# suite keeps them alive. Seeds come from fuzz/seeds/<target>/ (copied from the test data);
# the working corpus goes to fuzz/corpus/<target>/ (git-ignored). Any crash fails the run.
# Longer runs: see fuzz/README.md.
set -euo pipefail
cd "$(dirname "$0")"
secs="${FUZZ_SECONDS:-30}"
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi
targets=$(cargo fuzz list)
cargo +nightly fuzz build -O
for t in $targets; do
    mkdir -p "corpus/$t"
    seeds=()
    [ -d "seeds/$t" ] && seeds=("seeds/$t")
    echo "fuzz: $t for ${secs}s"
    log="corpus/$t.log"
    status=0
    cargo +nightly fuzz run -O "$t" "corpus/$t" "${seeds[@]}" -- \
        -max_total_time="$secs" -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
        >"$log" 2>&1 || status=$?
    grep -E "^stat::number_of_executed_units" "$log" || true
    if [ "$status" -ne 0 ]; then
        tail -n 40 "$log"
        echo "fuzz target $t failed (exit $status)"
        exit 1
    fi
done
echo "fuzz: all targets ran"
