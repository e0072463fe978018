#!/usr/bin/env bash
# Runs each tests/python/test_*.py in its own Python process, so
# that the native libraries one file loads (FMI Library and libcosim through
# libcosimpy, the pythonfmu controller FMU, fmpy's FMUs, EelSwimmer's library) are
# finalised at that process's own exit, under
#   - python -X faulthandler: a fatal signal prints the Python stack of every thread;
#   - glibc's malloc checking (libc_malloc_debug.so preloaded, as glibc >= 2.34 needs,
#     with MALLOC_CHECK_=3 and GLIBC_TUNABLES=glibc.malloc.check=3): heap corruption
#     aborts at the call that finds it, with a message, instead of later or never.
# A file fails if pytest fails in it or if its process does not exit with pytest's
# status 0 (an abort at interpreter exit after its tests passed fails too).
#   tests/python/run_each.sh [PYTEST_ARGS...]
set -uo pipefail
cd "$(dirname "$0")/../.."
python=${PYTHON:-.venv/bin/python}
malloc_debug=$(gcc -print-file-name=libc_malloc_debug.so.0)
if [[ ! -f $malloc_debug ]]; then
    echo "tests/python/run_each.sh: glibc's libc_malloc_debug.so.0 not found" >&2
    exit 1
fi
# The number before WORD in a pytest summary line, 0 if absent.
count() {
    local n
    n=$(grep -oE "[0-9]+ $1\b" <<<"$2" | grep -oE "^[0-9]+")
    echo "${n:-0}"
}
# The files whose tests load the FMU through CasADi run without the malloc checker:
# CasADi opens the FMU's library so that its malloc and realloc bind to libc itself
# (LD_DEBUG=bindings shows it), past the preloaded checker, which sees the rest of the
# process; with the two mixed, glibc's realloc aborts inside fmi2Instantiate ("realloc():
# invalid old size"). Without the checker the same run is clean, and under valgrind
# memcheck too: that path runs there instead (tests/valgrind/python.sh, path casadi,
# which fails on any invalid read, write or free).
casadi_loads_the_fmu=(tests/python/test_casadi.py tests/python/test_optimal_control.py)
checked() {
    local f
    for f in "${casadi_loads_the_fmu[@]}"; do
        [[ $1 == "$f" ]] && return 1
    done
    return 0
}
passed=0
failed=0
bad=()
for file in tests/python/test_*.py; do
    log=$(mktemp)
    status=0
    if checked "$file"; then
        preload=(LD_PRELOAD=$malloc_debug MALLOC_CHECK_=3 GLIBC_TUNABLES=glibc.malloc.check=3)
    else
        preload=()
    fi
    env "${preload[@]}" \
        "$python" -X faulthandler -m pytest -p no:cacheprovider "$file" "$@" 2>&1 | tee "$log"
    status=${PIPESTATUS[0]}
    summary=$(grep -E "[0-9]+ (passed|failed|errors?)\b.* in [0-9.]+s" "$log" | tail -1)
    n_passed=$(count passed "$summary")
    n_failed=$(($(count failed "$summary") + $(count "errors?" "$summary")))
    rm -f "$log"
    passed=$((passed + n_passed))
    failed=$((failed + n_failed))
    if [[ $status -ne 0 ]]; then
        if [[ $n_failed -eq 0 && $status -gt 128 ]]; then
            echo "tests/python/run_each.sh: $file: its tests passed, then the process died of signal $((status - 128)) at exit" >&2
            failed=$((failed + 1))
        fi
        bad+=("$file (exit $status)")
    fi
done
echo "python: $passed passed, $failed failed"
if [[ ${#bad[@]} -gt 0 ]]; then
    printf 'tests/python/run_each.sh: failed: %s\n' "${bad[@]}" >&2
    exit 1
fi
[[ $passed -gt 0 ]] || { echo "tests/python/run_each.sh: no test ran" >&2; exit 1; }
