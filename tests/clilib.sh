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

# check NAME COMMAND...: passes when the command exits 0.
check() {
    name=$1
    shift
    if "$@"; then ok "$name"; else notok "$name"; fi
}
