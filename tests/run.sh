#!/bin/sh
# run.sh: runs the unit-test programs and the end-to-end CLI tests, then
# prints one summary line "N passed, N failed" (exit 1 if any failed).
# Environment: TFGEN (the binary), BUILD (where the test programs are),
# TFGEN_TEST_JOBS (how many CLI scripts run at once; default: the cores).
# The scripts share nothing but the binary (each works in its own mktemp
# directory), so they run side by side; their logs are printed whole, in
# name order, as each would be alone.
: "${BUILD:=build}" "${TFGEN:=$BUILD/tfgen}"
export TFGEN
passed=0
failed=0
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
log=$logs/unit.log
for t in "$@"; do
    "$BUILD/$t" >"$log" 2>&1
    status=$?
    cat "$log"
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    p=${p:-0}
    f=${f:-0}
    # A program that crashed before cmocka's summary counts as one failure.
    if [ "$status" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
    fi
    passed=$((passed + p))
    failed=$((failed + f))
done
jobs=${TFGEN_TEST_JOBS:-$(nproc 2>/dev/null || echo 1)}
for s in tests/cli_*.sh; do
    [ -f "$s" ] && echo "$s"
done | xargs -P "$jobs" -I{} sh -c 'sh "$1" >"$2/$(basename "$1").log" 2>&1' sh {} "$logs"
for s in tests/cli_*.sh; do
    [ -f "$s" ] || continue
    l=$logs/$(basename "$s").log
    # A script that left no log at all did not run: one failure.
    if [ ! -f "$l" ]; then
        echo "not ok - $s did not run"
        failed=$((failed + 1))
        continue
    fi
    cat "$l"
    p=$(grep -c '^ok ' "$l")
    f=$(grep -c '^not ok ' "$l")
    passed=$((passed + p))
    failed=$((failed + f))
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
