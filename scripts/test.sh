#!/usr/bin/env bash
# Runs every test of the project, installing what the tests need:
#   1. builds target/fmu/EelSwimmer.fmu and runs its default experiment (fmu-build),
#   2. the Rust tests of the whole workspace, in release (importer tests load the FMU),
#   3. the memory check of the packaged library under valgrind (tests/valgrind/run.sh),
#   4. the Python tests (fmpy) in .venv, created and filled from tests/python/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS

cargo run --release -p fmu-build
cargo test --workspace --release
tests/valgrind/run.sh

if [[ ! -x .venv/bin/python ]]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

status=0
.venv/bin/python -m pytest tests/python || status=$?
if [[ $status -eq 5 ]]; then
    echo "scripts/test.sh: pytest collected no tests" >&2
    exit 1
fi
if [[ $status -ne 0 ]]; then
    exit "$status"
fi
echo "scripts/test.sh: all tests passed in $((SECONDS - started)) s"
