#!/usr/bin/env bash
# Memory check of the packaged FMU: compiles driver.c,
# extracts binaries/linux64/EelSwimmer.so from target/fmu/EelSwimmer.fmu and
# runs the driver under valgrind memcheck, CYCLES (default 100) times through
# instantiate, initialise, 1000 steps, get/set/serialise/deserialise state,
# reset and free. Fails on any memcheck error or definite/indirect leak.
#   tests/valgrind/run.sh [CYCLES]
# The body is coarse (solver.cells = 8) and steps are 10 ms, so that 100 x 1000
# steps take minutes, not hours, under valgrind.
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles=${1:-100}
fmu=target/fmu/EelSwimmer.fmu
if [[ ! -f $fmu ]]; then
    cargo run --release -p fmu-build
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

python3 - "$fmu" "$work" <<'PY'
import re, sys, zipfile
fmu, work = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(fmu) as z:
    with open(f"{work}/EelSwimmer.so", "wb") as out:
        out.write(z.read("binaries/linux64/EelSwimmer.so"))
    xml = z.read("modelDescription.xml").decode()
guid = re.search(r'guid="([^"]+)"', xml).group(1)
open(f"{work}/guid", "w").write(guid)
PY
gcc -std=c99 -O1 -g -Wall -Wextra -Werror -o "$work/driver" tests/valgrind/driver.c -ldl

valgrind --tool=memcheck --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect \
    --error-exitcode=1 \
    "$work/driver" "$work/EelSwimmer.so" "$(cat "$work/guid")" "$cycles"
echo "tests/valgrind/run.sh: $cycles cycles clean under memcheck"
