#!/usr/bin/env bash
# Memory check of the Python importer paths: one short simulation of
# target/fmu/EelSwimmer.fmu through fmpy, through libcosim (libcosimpy), through
# libcosim with the pythonfmu heading controller FMU, and through CasADi's FMU import
# (its ODE, Jacobian and a few RK4 steps) (tests/valgrind/importers.py),
# each in its own Python process under valgrind memcheck, from start to the end of
# interpreter finalisation and the unloading of the native libraries.
# PYTHONMALLOC=malloc makes every Python allocation visible to memcheck; Python's own
# suppressions (CPython's Misc/valgrind-python.supp, shipped by Debian's python3
# package as /usr/lib/valgrind/python3.supp) silence its known false positives;
# tests/valgrind/loader.supp one of the dynamic loader's (it says why).
# Fails on any memcheck error (invalid read/write, invalid or mismatched free,
# uninitialised value used). Leaks are not counted: an interpreter leaves its
# objects to the OS at exit.
# The interpreter is Debian's /usr/bin/python3 (3.11, package python3), in its own
# venv with the pinned tests/python/requirements.txt, made once per machine under
# $EELSWIMMER_TOOLS (default ~/.cache/eelswimmer-tools/valgrind-venv): the pyenv
# build of 3.11.7 that .venv uses is not clean under memcheck by itself (`python -c
# pass` gives 20 uninitialised-value errors from _PyLong_FromByteArray), Debian's is,
# and the script checks that first, so that every error reported is the importers'.
#   tests/valgrind/python.sh [PATH...]     (default: fmpy libcosim pythonfmu casadi)
set -euo pipefail
cd "$(dirname "$0")/../.."
fmu=${EELSWIMMER_FMU:-target/fmu/EelSwimmer.fmu}
supp=/usr/lib/valgrind/python3.supp
for needed in /usr/bin/python3 "$supp"; do
    if [[ ! -e $needed ]]; then
        echo "tests/valgrind/python.sh: $needed not found (Debian packages python3, python3-venv)" >&2
        exit 1
    fi
done
venv="${EELSWIMMER_TOOLS:-$HOME/.cache/eelswimmer-tools}/valgrind-venv"
if ! cmp -s tests/python/requirements.txt "$venv/requirements.txt"; then
    rm -rf "$venv"
    /usr/bin/python3 -m venv "$venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        -r tests/python/requirements.txt
    cp tests/python/requirements.txt "$venv/requirements.txt"
fi
python="$venv/bin/python"
memcheck=(valgrind --tool=memcheck --error-exitcode=99 --leak-check=no
    --suppressions="$supp" --suppressions=tests/valgrind/loader.supp --num-callers=30)
paths=("$@")
[[ ${#paths[@]} -gt 0 ]] || paths=(fmpy libcosim pythonfmu casadi)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m pythonfmu build -f examples/heading_controller_fmu.py examples/heading_pi.py \
    -d "$work" >/dev/null

if ! PYTHONMALLOC=malloc "${memcheck[@]}" --log-file="$work/baseline.log" "$python" -c pass; then
    cat "$work/baseline.log" >&2
    echo "tests/valgrind/python.sh: $python is not clean under memcheck by itself" >&2
    exit 1
fi
for path in "${paths[@]}"; do
    started=$SECONDS
    status=0
    PYTHONMALLOC=malloc "${memcheck[@]}" --log-file="$work/$path.log" "$python" tests/valgrind/importers.py "$path" "$fmu" "$work/HeadingController.fmu" \
        || status=$?
    summary=$(grep "ERROR SUMMARY" "$work/$path.log" | tail -1)
    echo "tests/valgrind/python.sh: $path: exit $status, ${summary#==*== } ($((SECONDS - started)) s)"
    if [[ $status -ne 0 ]]; then
        cat "$work/$path.log" >&2
        exit 1
    fi
done
