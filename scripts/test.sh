#!/usr/bin/env bash
# Runs every test of the project, installing what the tests need:
#   0. installs, once per machine, the cross toolchains (scripts/install-cross-tools.sh),
#   1. builds target/fmu/EelSwimmer.fmu and runs its default experiment (fmu-build),
#   2. the Rust tests of the whole workspace, in release (importer tests load the FMU),
#   3. the memory check of the packaged library under valgrind (tests/valgrind/run.sh),
#   4. the Python tests (fmpy, CasADi) in .venv, created and filled from
#      tests/python/requirements.txt, with the project's package (python/) installed,
#      each file in its own process (tests/python/run_each.sh), then one short run through
#      each of fmpy, libcosim and pythonfmu under valgrind (tests/valgrind/python.sh, with
#      Debian's python3 in a venv of its own under $EELSWIMMER_TOOLS),
#   5. with fmi-sim (a Rust FMI importer from crates.io, pinned, --locked, patched for
#      FMI 3 arrays: scripts/install-fmi-sim.sh, docs/importers.md) installed into
#      $EELSWIMMER_TOOLS (default ~/.cache/eelswimmer-tools, outside the clone so that a
#      later run on the same machine finds it built),
#   6. the other platforms' libraries under wine and qemu, compared bit for bit with
#      linux64 (tests/cross/run.sh),
#   7. a second clone of HEAD builds byte-identical FMUs (tests/reproducible/run.sh).
# First of all, no comment may cite a document outside the repository or an issue number
# (scripts/rewrite-citations.py --check; without --check it rewrites them).
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS

python3 scripts/rewrite-citations.py --check
scripts/install-cross-tools.sh
cargo run --release -p fmu-build
cargo test --workspace --release
tests/valgrind/run.sh

if [[ ! -x .venv/bin/python ]]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
# The project's Python package (python/), as a user installs it.
.venv/bin/python -m pip install --quiet --disable-pip-version-check --no-deps --force-reinstall ./python

scripts/install-fmi-sim.sh
export FMI_SIM="${EELSWIMMER_TOOLS:-$HOME/.cache/eelswimmer-tools}/bin/fmi-sim"

# Each test file in its own process, under faulthandler and glibc's malloc checking.
tests/python/run_each.sh
# The fmpy, libcosim and pythonfmu paths under valgrind, to interpreter exit.
tests/valgrind/python.sh
# The win64 and aarch64 libraries under wine and qemu, compared with linux64 bit for bit.
tests/cross/run.sh
# Two clones, byte-identical FMI 2 and FMI 3 archives.
tests/reproducible/run.sh
echo "scripts/test.sh: all tests passed in $((SECONDS - started)) s"
