#!/usr/bin/env bash
# The fuzzing campaign (outside CI; CI replays its corpus in tests/robust_fuzz.rs).
#   scripts/fuzz.sh [SECONDS]   fuzz fmi2_calls for SECONDS (default 1800), then
#                               minimise the corpus (cargo fuzz cmin).
# Installs cargo-fuzz if missing. Runs on the stable toolchain: libFuzzer's
# coverage instrumentation works there; AddressSanitizer needs nightly, so the
# build uses --sanitizer none (the target is safe Rust above the C boundary, and
# tests/valgrind/run.sh checks the memory of the packaged library).
# Crashes land in fuzz/artifacts/fmi2_calls/; copy each into fuzz/regressions/
# (replayed by the test suite) once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-1800}

if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
corpus=fuzz/corpus/fmi2_calls
mkdir -p "$corpus"
cargo fuzz build --sanitizer none fmi2_calls
# One job: the machine's cores are shared. Inputs stay small (the decoder
# reads at most 256 operations); 20 s per input is a hang.
cargo fuzz run --sanitizer none fmi2_calls "$corpus" -- \
    -max_total_time="$seconds" -timeout=20 -max_len=4096 -rss_limit_mb=2048 \
    -print_final_stats=1
# Edge coverage only (-use_counters=0): the same edges from a much smaller corpus.
cargo fuzz cmin --sanitizer none fmi2_calls "$corpus" -- -use_counters=0
