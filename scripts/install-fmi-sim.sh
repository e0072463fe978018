#!/usr/bin/env bash
# Installs fmi-sim (a Rust FMI simulator from crates.io, pinned) into
# $EELSWIMMER_TOOLS/bin (default ~/.cache/eelswimmer-tools), patched with
# tests/tools/fmi-sim-$FMI_SIM_VERSION-arrays.patch: release 0.7.0 reads every FMI 3
# output with nValues = 1, arrays included, which the standard (and this FMU) refuses;
# the patch reads an array's element count from its <Dimension start> sizes, gets it
# whole and writes one CSV column per element, name[1], name[2], ... (docs/importers.md).
#
# The crate's source comes through cargo: a scratch manifest depending on
# fmi-sim = "=$FMI_SIM_VERSION", whose `cargo metadata` unpacks it into cargo's registry
# and names where; it is copied, patched (patch -p1) and installed with its own
# Cargo.lock (--locked). Its build (bindgen) needs libclang (the pinned wheel in .venv,
# which scripts/test.sh fills before calling this) and the compiler's builtin headers
# (stddef.h), which the wheel lacks: gcc's are used.
# A stamp (version and the patch's sha256) says which build is installed: a run with
# the same stamp returns at once; any other installed fmi-sim (the stock release, an
# older patch) is replaced.
set -euo pipefail
cd "$(dirname "$0")/.."

FMI_SIM_VERSION=0.7.0
tools="${EELSWIMMER_TOOLS:-$HOME/.cache/eelswimmer-tools}"
patch_file="$PWD/tests/tools/fmi-sim-$FMI_SIM_VERSION-arrays.patch"
stamp_file="$tools/fmi-sim.stamp"
stamp="fmi-sim $FMI_SIM_VERSION + $(sha256sum "$patch_file" | cut -d' ' -f1)"
if [[ -x "$tools/bin/fmi-sim" && -f "$stamp_file" && "$(cat "$stamp_file")" == "$stamp" ]]; then
    exit 0
fi
started=$SECONDS

scratch="$tools/fmi-sim-source"
rm -rf "$scratch"
mkdir -p "$scratch/src"
cat >"$scratch/Cargo.toml" <<EOF
[package]
name = "fmi-sim-source"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
fmi-sim = "=$FMI_SIM_VERSION"

[workspace]
EOF
: >"$scratch/src/lib.rs"
manifest="$(cargo metadata --quiet --format-version 1 --manifest-path "$scratch/Cargo.toml" |
    python3 -c 'import json, sys
print(next(p["manifest_path"] for p in json.load(sys.stdin)["packages"] if p["name"] == "fmi-sim"))')"

patched="$tools/fmi-sim-$FMI_SIM_VERSION-patched"
rm -rf "$patched"
cp -r "$(dirname "$manifest")" "$patched"
chmod -R u+w "$patched"
patch --quiet -p1 -d "$patched" <"$patch_file"

libclang_dir="$(.venv/bin/python -c 'import clang.native, os; print(os.path.dirname(clang.native.__file__))')"
# --force: replaces a stock fmi-sim of the same version (cargo would keep it).
LIBCLANG_PATH="$libclang_dir" BINDGEN_EXTRA_CLANG_ARGS="-I$(cc -print-file-name=include)" \
    cargo install --quiet --locked --force --path "$patched" --root "$tools" --target-dir "$tools/build"
echo "$stamp" >"$stamp_file"
echo "install-fmi-sim.sh: $stamp installed in $((SECONDS - started)) s"
