#!/bin/sh
# run.sh: runs the unit-test programs and the end-to-end CLI tests, then
# prints one summary line "N passed, N failed" (exit 1 if any failed).
# Environment: TFGEN (the binary), BUILD (where the test programs are).
: "${BUILD:=build}" "${TFGEN:=$BUILD/tfgen}"
export TFGEN
passed=0
failed=0
log=$(mktemp)
trap 'rm -f "$log"' EXIT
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
for s in tests/cli_*.sh; do
    [ -f "$s" ] || continue
    sh "$s" >"$log" 2>&1
    cat "$log"
    p=$(grep -c '^ok ' "$log")
    f=$(grep -c '^not ok ' "$log")
    passed=$((passed + p))
    failed=$((failed + f))
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
