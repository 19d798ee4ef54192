# clilib.sh: what every end-to-end test script shares; sourced by
# tests/cli_*.sh, not run itself.  Sets TFGEN (absolute), a scratch
# directory $tmp removed on exit, and the TAP-like reporters that
# tests/run.sh counts.
: "${TFGEN:=build/tfgen}"
case $TFGEN in /*) ;; *) TFGEN=$PWD/$TFGEN ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0

ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); echo "not ok $n - $1"; }

# checked NAME: passes when the command just before it exited 0 (for a
# condition that is a list, a && b, rather than one command).
checked() {
    if [ $? -eq 0 ]; then ok "$1"; else notok "$1"; fi
}

# chain_model N K C MASSES [LINE...]: on standard output, a chain of N
# masses m0 ... m(N-1), m0 linked to ground, every link k = K and c = C, the
# force on m0, then each LINE.  MASSES is 1.i (mass mi of "1.i" kg) or
# grams (1 to 9 g, repeating).
chain_model() {
    cn=$1 ck=$2 cc=$3 cm=$4
    shift 4
    echo "units si"
    i=0
    while [ $i -lt "$cn" ]; do
        if [ "$cm" = grams ]; then echo "mass m$i 0.00$((i % 9 + 1))"; else echo "mass m$i 1.$i"; fi
        i=$((i + 1))
    done
    echo "link g m0 ground $ck $cc"
    i=1
    while [ $i -lt "$cn" ]; do echo "link l$i m$((i - 1)) m$i $ck $cc"; i=$((i + 1)); done
    echo "force m0"
    for line in "$@"; do echo "$line"; done
}

# finegrid WHAT ORACLE MODEL: the fine-grid search ORACLE
# (tests/finegrid_peaks.py or tests/finegrid_respeaks.py) of MODEL from 0.01
# to 1000 Hz on 30000 frequencies passes: every maximum above -300 dB is a
# reported peak to 1e-7.  Skipped under valgrind, where a table that long
# takes minutes.
finegrid() {
    if [ "${TFGEN_MEMCHECK:-0}" = 1 ]; then
        ok "$1: fine-grid search # skip under valgrind (30000 frequencies)"
        return
    fi
    python3 "$2" "$TFGEN" "$3" 0.01 1000 30000 >"$tmp/finegrid.out" 2>&1
    check "$1: every fine-grid maximum above -300 dB is reported: $(cat "$tmp/finegrid.out")" \
        [ $? -eq 0 ]
}

# check NAME COMMAND...: passes when the command exits 0.
check() {
    name=$1
    shift
    if "$@"; then ok "$name"; else notok "$name"; fi
}
