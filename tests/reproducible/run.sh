#!/usr/bin/env bash
# Two clones give byte-identical FMUs (docs/fmu-interface.md §4.3): builds the FMUs of a second
# clone of HEAD, at another path and with another target directory, and compares
# them byte for byte with this checkout's target/fmu (built by step 1 of
# scripts/test.sh). The clone lives at a path fixed for this checkout and its
# target directory in the tools directory, so that a second run on the same
# machine reuses the compiled dependencies; the clone's own crates are compiled
# from its own paths.
set -euo pipefail
cd "$(dirname "$0")/../.."

ours=(target/fmu/EelSwimmer.fmu target/fmu/fmi3/EelSwimmer.fmu)
for fmu in "${ours[@]}"; do
    [[ -f $fmu ]] || { echo "tests/reproducible: $fmu missing: run cargo run --release -p fmu-build first" >&2; exit 1; }
done
if [[ -n "$(git status --porcelain --untracked-files=no)" ]]; then
    # The clone is of HEAD: with uncommitted changes the two builds have different sources.
    echo "tests/reproducible: SKIPPED: the working tree has uncommitted changes (the check builds HEAD)" >&2
    exit 0
fi

tools="${EELSWIMMER_TOOLS:-$HOME/.cache/eelswimmer-tools}"
# One clone path per checkout: the same on every run of this checkout (so the
# compiled dependencies are reused), another for another checkout, so that two
# test runs on one machine never build in each other's clone.
checkout_key=$(pwd -P | sha256sum | cut -c1-12)
clone="/tmp/eelswimmer-reproducible/$checkout_key/clone"
rm -rf "$clone"
mkdir -p "$(dirname "$clone")"
git clone --quiet --no-hardlinks . "$clone"

out="$clone/fmu/EelSwimmer.fmu"
log="$(dirname "$clone")/build.log"
if ! (cd "$clone" && CARGO_TARGET_DIR="$tools/reproducible-target" \
    cargo run --release -p fmu-build -- --no-run --out "$out") >"$log" 2>&1; then
    cat "$log" >&2
    echo "tests/reproducible: FAILED: the second clone did not build (log above)" >&2
    exit 1
fi

theirs=("$out" "$clone/fmu/fmi3/EelSwimmer.fmu")
status=0
for i in "${!ours[@]}"; do
    if cmp -s "${ours[$i]}" "${theirs[$i]}"; then
        echo "tests/reproducible: ${ours[$i]} identical in a second clone ($(sha256sum < "${ours[$i]}" | cut -c1-16)..., $(stat -c %s "${ours[$i]}") bytes)"
    else
        echo "tests/reproducible: FAILED: ${ours[$i]} differs from the second clone's ${theirs[$i]}:" >&2
        python3 - "${ours[$i]}" "${theirs[$i]}" >&2 <<'PY'
import sys, zipfile
a, b = (dict((i.filename, i.CRC) for i in zipfile.ZipFile(p).infolist()) for p in sys.argv[1:])
for name in sorted(set(a) | set(b)):
    if a.get(name) != b.get(name):
        print(f"  entry {name}: crc {a.get(name)} vs {b.get(name)}")
PY
        status=1
    fi
done
rm -rf "$clone"
exit $status
