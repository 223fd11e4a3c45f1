#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs the system packages it needs
# (CGAL for the reference harness, GMP and MPFR for exact rational oracles), then runs
# formatting, lints and every test (CGAL differential tests included, never skipped).
# `.ci/run` calls exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for p in libcgal-dev libgmp-dev libmpfr-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
    echo "installing ${need[*]}"
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}"
fi

# A CI build is cold: incremental artefacts would only cost disk (several GB) and time.
export CARGO_INCREMENTAL=0

# Free disk space, in GiB, where the builds go. A cold run takes about 3.3 GiB: the test build
# (1.0) and the instrumented fuzz build (2.1); the CI machine's disk has filled before.
# (The target directory may not exist yet: then the working directory's disk is measured;
# an unreadable figure counts as 0, i.e. short.)
free_gib() {
    local d="${CARGO_TARGET_DIR:-.}"
    [ -d "$d" ] || d=.
    local g
    g=$(df -Pk "$d" 2>/dev/null | awk 'NR == 2 { printf "%d", $4 / 1048576 }') || true
    echo "${g:-0}"
}
echo "disk: $(free_gib) GiB free before the build"

cargo fmt --all --check
cargo clippy --all-targets --features cgal -- -D warnings
cargo test --features cgal

# The fuzz targets (fuzz/, cargo-fuzz on nightly): builds them and runs each for FUZZ_SECONDS
# (default 30 s) so that they keep compiling and keep passing; see fuzz/README.md.
# The fuzz build does not reuse the test build. When the disk is short, the test build (no
# longer needed) is removed first, and the run says so.
echo "disk: $(free_gib) GiB free after the tests"
if [ "$(free_gib)" -lt 4 ]; then
    echo "disk: under 4 GiB free; removing the test build (cargo clean) before the fuzz build"
    cargo clean
fi
bash fuzz/run-short.sh
echo "disk: $(free_gib) GiB free at the end"
