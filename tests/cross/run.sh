#!/usr/bin/env bash
# The FMU's binaries for every platform (docs/cross-compiling.md), from
# target/fmu/EelSwimmer.fmu:
#   1. linux64 and aarch64-linux: no GLIBC_ symbol version above the baseline
#      (objdump -T); win64: imports only Windows system DLLs; darwin64: a
#      universal Mach-O with x86_64 and arm64 (it cannot be run here);
#   2. driver.c, built natively, with mingw-w64 and with the aarch64 cross gcc,
#      runs the default experiment and a rollback on linux64 (natively), win64
#      (wine64) and aarch64-linux (qemu-aarch64); compare.py then requires every
#      output of every platform to be bit-identical to linux64's, and prints the
#      largest difference in ulp of each variable that is not;
#   3. the FMI 3 archive (target/fmu/fmi3/EelSwimmer.fmu): the same libraries
#      under FMI 3's folders (x86_64-linux, x86_64-windows, aarch64-linux,
#      aarch64-darwin, x86_64-darwin), and driver3.c, the FMI 3.0 Co-Simulation
#      driver, runs the same experiment and rollback on the three runnable
#      platforms; compare.py holds each against the FMI 2 linux64 run.
# Needs scripts/install-cross-tools.sh run once on the machine.
#   tests/cross/run.sh [FMU [FMI3_FMU]]
set -euo pipefail
cd "$(dirname "$0")/../.."
fmu=${1:-target/fmu/EelSwimmer.fmu}
fmu3=${2:-$(dirname "$fmu")/fmi3/$(basename "$fmu")}
glibc_baseline=2.17
tools="${EELSWIMMER_TOOLS:-$HOME/.cache/eelswimmer-tools}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# An archive's libraries (as DIR/PLATFORM-LIBRARY), its platforms (DIR/platforms,
# in the archive's order) and its modelDescription.xml (DIR/modelDescription.xml).
unpack_archive() {
    python3 - "$1" "$2" <<'PY'
import sys, zipfile
fmu, work = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(fmu) as z:
    names = z.namelist()
    for name in names:
        if name.startswith("binaries/"):
            platform, library = name.split("/")[1:3]
            with open(f"{work}/{platform}-{library}", "wb") as out:
                out.write(z.read(name))
    with open(f"{work}/modelDescription.xml", "wb") as out:
        out.write(z.read("modelDescription.xml"))
with open(f"{work}/platforms", "w") as out:
    out.write(" ".join(n.split("/")[1] for n in names if n.startswith("binaries/")) + "\n")
PY
}

# The libraries, the GUID and the outputs (type:vr:name) from the archive.
unpack_archive "$fmu" "$work"
python3 - "$work" <<'PY'
import sys
import xml.etree.ElementTree as ET
work = sys.argv[1]
root = ET.parse(f"{work}/modelDescription.xml").getroot()
open(f"{work}/guid", "w").write(root.get("guid"))
kinds = {"Real": "R", "Integer": "I", "Boolean": "B"}
with open(f"{work}/outputs", "w") as out:
    for v in root.iter("ScalarVariable"):
        if v.get("causality") == "output":
            kind = next(kinds[c.tag] for c in v if c.tag in kinds)
            out.write(f"{kind}:{v.get('valueReference')}:{v.get('name')}\n")
PY
read -r -a platforms <"$work/platforms"
guid=$(cat "$work/guid")
mapfile -t outputs <"$work/outputs"
echo "tests/cross: $fmu holds ${platforms[*]}; ${#outputs[@]} outputs compared"
for wanted in linux64 win64 aarch64-linux darwin64; do
    if [[ " ${platforms[*]} " != *" $wanted "* ]]; then
        echo "tests/cross: FAIL: the FMU has no binaries/$wanted (built with --targets or --no-cross?)" >&2
        exit 1
    fi
done

# Highest GLIBC_x.y version that an ELF library's dynamic symbols require.
max_glibc() {
    "$1" -T "$2" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -n 1
}
check_glibc() {
    local objdump=$1 library=$2 highest
    highest=$(max_glibc "$objdump" "$library")
    if [[ -z $highest || $(printf '%s\n%s\n' "$highest" "$glibc_baseline" | sort -V | tail -n 1) != "$glibc_baseline" ]]; then
        echo "tests/cross: FAIL: $(basename "$library") needs GLIBC_$highest, above the baseline $glibc_baseline" >&2
        "$objdump" -T "$library" | grep GLIBC_ >&2
        exit 1
    fi
    echo "tests/cross: $(basename "$library"): highest symbol version GLIBC_$highest (baseline $glibc_baseline)"
}
check_glibc objdump "$work/linux64-EelSwimmer.so"
check_glibc aarch64-linux-gnu-objdump "$work/aarch64-linux-EelSwimmer.so"

dlls=$(x86_64-w64-mingw32-objdump -p "$work/win64-EelSwimmer.dll" | sed -n 's/^\s*DLL Name: //p' | sort -u | tr '\n' ' ')
for dll in $dlls; do
    case ${dll,,} in
    kernel32.dll | ntdll.dll | bcryptprimitives.dll | advapi32.dll | ws2_32.dll | userenv.dll | msvcrt.dll | api-ms-win-*) ;;
    *)
        echo "tests/cross: FAIL: EelSwimmer.dll imports $dll, which Windows does not provide" >&2
        exit 1
        ;;
    esac
done
echo "tests/cross: EelSwimmer.dll imports only system DLLs: $dlls"

darwin=$(python3 - "$work/darwin64-EelSwimmer.dylib" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
magic, count = struct.unpack(">II", data[:8])
assert magic == 0xCAFEBABE, f"not a universal Mach-O (magic {magic:#x})"
cpus = {0x01000007: "x86_64", 0x0100000C: "arm64"}
print(" ".join(sorted(cpus.get(struct.unpack(">I", data[8 + 20 * i:12 + 20 * i])[0], "?")
                      for i in range(count))))
PY
)
if [[ $darwin != "arm64 x86_64" ]]; then
    echo "tests/cross: FAIL: EelSwimmer.dylib holds [$darwin], not arm64 and x86_64" >&2
    exit 1
fi
echo "tests/cross: EelSwimmer.dylib is universal ($darwin); not run here (no macOS)"

# The drivers, one per platform.
cflags=(-std=c99 -O1 -Wall -Wextra -Werror)
gcc "${cflags[@]}" -o "$work/driver-linux64" tests/cross/driver.c -ldl
x86_64-w64-mingw32-gcc "${cflags[@]}" -o "$work/driver-win64.exe" tests/cross/driver.c
aarch64-linux-gnu-gcc "${cflags[@]}" -o "$work/driver-aarch64-linux" tests/cross/driver.c -ldl

"$work/driver-linux64" "$work/linux64-EelSwimmer.so" "$guid" "${outputs[@]}" >"$work/linux64.txt"
qemu-aarch64 -L /usr/aarch64-linux-gnu "$work/driver-aarch64-linux" \
    "$work/aarch64-linux-EelSwimmer.so" "$guid" "${outputs[@]}" >"$work/aarch64-linux.txt"

# wine: its own prefix under the tools folder; the DLL and the driver side by side,
# so that LoadLibrary finds the DLL in the application's folder. Wine 8 lacks
# bcryptprimitives.dll (ProcessPrng, which Rust's std imports): a stand-in from
# bcryptprimitives.c goes beside them, as a test fixture.
export WINEPREFIX="$tools/wine-prefix" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
mkdir -p "$work/win64"
cp "$work/driver-win64.exe" "$work/win64/driver.exe"
cp "$work/win64-EelSwimmer.dll" "$work/win64/EelSwimmer.dll"
x86_64-w64-mingw32-gcc -shared -O1 -o "$work/win64/bcryptprimitives.dll" \
    tests/cross/bcryptprimitives.c -ladvapi32
(cd "$work/win64" && /usr/lib/wine/wine64 driver.exe EelSwimmer.dll "$guid" "${outputs[@]}") >"$work/win64.txt"

for run in linux64 win64 aarch64-linux; do
    grep '^rollback' "$work/$run.txt" | sed "s/^/tests\/cross: $run: /"
done
python3 tests/cross/compare.py "$work/linux64.txt" "$work/win64.txt" "$work/aarch64-linux.txt"

# The FMI 3 archive: its libraries (by folder), token and outputs (type:vr:name:count).
mkdir -p "$work/fmi3"
unpack_archive "$fmu3" "$work/fmi3"
python3 - "$work/fmi3" <<'PY'
import sys
import xml.etree.ElementTree as ET
work = sys.argv[1]
root = ET.parse(f"{work}/modelDescription.xml").getroot()
open(f"{work}/token", "w").write(root.get("instantiationToken"))
kinds = {"Float64": "F", "Int32": "I", "Boolean": "B"}
with open(f"{work}/outputs", "w") as out:
    for v in root.find("ModelVariables"):
        if v.get("causality") == "output":
            dims = [int(d.get("start")) for d in v.findall("Dimension")]
            out.write(f"{kinds[v.tag]}:{v.get('valueReference')}:{v.get('name')}:{dims[0] if dims else 1}\n")
PY
read -r -a platforms3 <"$work/fmi3/platforms"
token=$(cat "$work/fmi3/token")
mapfile -t outputs3 <"$work/fmi3/outputs"
echo "tests/cross: $fmu3 holds ${platforms3[*]}"
if [[ ${platforms3[*]} != "x86_64-linux x86_64-windows aarch64-linux aarch64-darwin x86_64-darwin" ]]; then
    echo "tests/cross: FAIL: the FMI 3 archive lacks platforms (built with --targets or --no-cross?)" >&2
    exit 1
fi
# One build per platform serves both archives.
for pair in linux64-EelSwimmer.so:x86_64-linux-EelSwimmer.so win64-EelSwimmer.dll:x86_64-windows-EelSwimmer.dll \
    aarch64-linux-EelSwimmer.so:aarch64-linux-EelSwimmer.so darwin64-EelSwimmer.dylib:aarch64-darwin-EelSwimmer.dylib \
    darwin64-EelSwimmer.dylib:x86_64-darwin-EelSwimmer.dylib; do
    cmp "$work/${pair%%:*}" "$work/fmi3/${pair##*:}"
done
echo "tests/cross: the FMI 3 archive's libraries are the FMI 2 archive's, byte for byte"

gcc "${cflags[@]}" -o "$work/driver3-linux" tests/cross/driver3.c -ldl
mkdir -p "$work/win64-fmi3"
x86_64-w64-mingw32-gcc "${cflags[@]}" -o "$work/win64-fmi3/driver3.exe" tests/cross/driver3.c
cp "$work/fmi3/x86_64-windows-EelSwimmer.dll" "$work/win64-fmi3/EelSwimmer.dll"
cp "$work/win64/bcryptprimitives.dll" "$work/win64-fmi3/"
aarch64-linux-gnu-gcc "${cflags[@]}" -o "$work/driver3-aarch64-linux" tests/cross/driver3.c -ldl
"$work/driver3-linux" "$work/fmi3/x86_64-linux-EelSwimmer.so" "$token" "${outputs3[@]}" >"$work/fmi3-x86_64-linux.txt"
qemu-aarch64 -L /usr/aarch64-linux-gnu "$work/driver3-aarch64-linux" \
    "$work/fmi3/aarch64-linux-EelSwimmer.so" "$token" "${outputs3[@]}" >"$work/fmi3-aarch64-linux.txt"
(cd "$work/win64-fmi3" && /usr/lib/wine/wine64 driver3.exe EelSwimmer.dll "$token" "${outputs3[@]}") >"$work/fmi3-x86_64-windows.txt"
for run in fmi3-x86_64-linux fmi3-x86_64-windows fmi3-aarch64-linux; do
    grep '^rollback' "$work/$run.txt" | sed "s/^/tests\/cross: $run: /"
done
# Against the FMI 2 run: the same values (array elements under their FMI 2
# names) and the same serialised state.
python3 tests/cross/compare.py "$work/linux64.txt" "$work/fmi3-x86_64-linux.txt" \
    "$work/fmi3-x86_64-windows.txt" "$work/fmi3-aarch64-linux.txt"
echo "tests/cross/run.sh: all platforms passed, FMI 2 and FMI 3"
