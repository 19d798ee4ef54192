#!/bin/sh
# memcheck.sh: the end-to-end CLI tests with every tfgen run under valgrind
# memcheck; fails on any memory error or leak (definite, indirect, possible).
# Usage: sh tests/memcheck.sh BINARY   (make memcheck)
bin=$1
case $bin in /*) ;; *) bin=$PWD/$bin ;; esac
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
supp=$PWD/tests/valgrind.supp
# The wrapper stands in for the binary: valgrind's own messages go to one log
# file per run, so the tests see tfgen's stdout, stderr and exit status as
# they are (an error also makes the run exit 99, which the tests notice).
{
    echo '#!/bin/sh'
    echo "exec valgrind --quiet --error-exitcode=99 --leak-check=full \\"
    echo "    --show-leak-kinds=definite,indirect,possible \\"
    echo "    --errors-for-leak-kinds=definite,indirect,possible \\"
    echo "    --suppressions='$supp' --log-file='$logs/vg.%p.log' '$bin' \"\$@\""
} >"$logs/tfgen"
chmod +x "$logs/tfgen"
OPENBLAS_NUM_THREADS=1 TFGEN_MEMCHECK=1 TFGEN=$logs/tfgen sh tests/run.sh
status=$?
runs=$(ls "$logs" | grep -c '^vg\.')
bad=0
for f in "$logs"/vg.*.log; do
    [ -s "$f" ] || continue
    bad=$((bad + 1))
    echo "--- valgrind: $(basename "$f")"
    cat "$f"
done
echo "memcheck: $runs tfgen runs under valgrind, $bad with errors or leaks"
[ "$status" -eq 0 ] && [ "$bad" -eq 0 ] && [ "$runs" -gt 0 ]
