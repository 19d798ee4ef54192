#!/bin/sh
# cli_options.sh: the command line without surprises: usage errors in one
# line and a pointer to --help, options that do not apply or are repeated,
# --equations STYLE, nested --figures directories, and header numbers as
# written (the shortest decimal that reads back to the same double).
. "$(dirname "$0")/clilib.sh"

# cond NAME EXPR: passes when the shell expression EXPR is true.
cond() {
    if eval "$2"; then ok "$1"; else notok "$1"; fi
}

# usage NAME MESSAGE ARGS...: exit 2, stderr exactly "tfgen: MESSAGE" and
# the pointer to --help, nothing on stdout, no -o file.
usage() {
    name=$1 msg=$2
    shift 2
    rm -f "$tmp/out"
    "$TFGEN" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    want=$(printf 'tfgen: %s\n%s' "$msg" "try 'tfgen --help'")
    if [ "$status" -eq 2 ] && [ "$(cat "$tmp/stderr")" = "$want" ] && [ ! -s "$tmp/stdout" ] &&
        [ ! -e "$tmp/out" ]; then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(cat "$tmp/stderr"))"
    fi
}

# --- one line and a pointer, never the whole help --------------------------
usage "unknown option" "unknown option '--bogus'" --bogus
usage "--digits 0" "--digits: expected 1 to 17, got '0'" --tf --digits 0
usage "--points -5" "--points: expected a positive integer, got '-5'" --points -5
usage "--quantity accel" "--quantity: expected disp, vel or acc, got 'accel'" --quantity accel
usage "missing value" "option '--fmax' needs a value" --fmax

# --- an option the report does not use names both -----------------------------
usage "--poles --tf-style matlab" "--tf-style: only with --tf, not with --poles" \
    --poles --tf-style matlab
usage "--digits 3 --bode" "--digits: only with --tf, not with --bode" --digits 3 --bode
usage "--digits without a report: the default --bode" "--digits: only with --tf, not with --bode" \
    --digits 3
usage "--figures --format csv" "--format does not apply to --figures" \
    --figures "$tmp/fig" --format csv
check "--figures --format csv writes no directory" [ ! -e "$tmp/fig" ]
usage "--modes --fmin" "--fmin: only with --bode, --tf, --peaks, --paper-peaks, --figures, --response, --response-peaks, --sweep, --psd or --weighting-curve, not with --modes" \
    --modes --fmin 1
usage "--tmax with --bode" "--tmax: only with --figures, --impulse, --sine or --step, not with --bode" \
    --tmax 1
usage "-o with --figures" "-o does not apply to --figures" --figures "$tmp/fig" -o "$tmp/out"
usage "two reports" "--poles and --zeros: only one report per run" --poles --zeros

# --- a repeated option with a value is refused, not silently the last one ------
usage "--fmin twice" "--fmin given twice" --fmin 1 --fmin 2
usage "--output twice" "--output given twice" --output head --output seat
usage "-o twice" "-o given twice" -o "$tmp/out" -o "$tmp/out2"
usage "--sine twice" "--sine given twice" --sine 1 --sine 2
"$TFGEN" --set mass.seat=12 --set mass.head=5 --points 3 >/dev/null 2>"$tmp/e"
st=$?
cond "--set may repeat" '[ $st -eq 0 ] && [ ! -s "$tmp/e" ]'
"$TFGEN" --bode --bode --points 3 >/dev/null 2>"$tmp/e"
check "a report flag given twice is one report" [ $? -eq 0 ]

# --- --equations STYLE as --figures DIR -----------------------------------------
"$TFGEN" --equations=latex >"$tmp/eq1.tex" &&
    "$TFGEN" --equations latex >"$tmp/eq2.tex"
check "--equations latex is --equations=latex" cmp -s "$tmp/eq1.tex" "$tmp/eq2.tex"
check "--equations latex writes LaTeX" grep -q '^\\documentclass' "$tmp/eq2.tex"
"$TFGEN" --equations text >"$tmp/eq3.txt" && "$TFGEN" --equations >"$tmp/eq4.txt"
check "--equations text is the default" cmp -s "$tmp/eq3.txt" "$tmp/eq4.txt"
usage "--equations pdf" "--equations: expected text or latex, got 'pdf'" --equations pdf
usage "--equations with two arguments" "unexpected argument 'latex'" --equations latex latex

# --- --figures creates missing parents, and removes them when it fails --------
"$TFGEN" --figures "$tmp/a/b/c" >"$tmp/stdout" 2>"$tmp/e"
st=$?
cond "--figures a/b/c creates the parents" '[ $st -eq 0 ] && [ -s "$tmp/a/b/c/fig20_bode.gp" ]'
# A model whose figures fail late (the typeset transfer functions' poles
# cannot be settled: a chain on a damper alone beside stiff springs).
printf 'units si\nmass m0 2.6015\nmass m1 65.1014\nmass m2 0.00239134\nmass m3 0.00509932\nlink l0 m0 m1 0.0205032 0\nlink l1 m1 m2 2.42706e+06 61.6643\nlink l2 m2 m3 3.28386 0\nlink l3 m3 ground 0 0.000214189\nforce m0\n' \
    >"$tmp/unsettled.model"
"$TFGEN" --model "$tmp/unsettled.model" --figures "$tmp/x/y/z" >/dev/null 2>"$tmp/e"
st=$?
cond "a failed --figures x/y/z leaves none of x, y, z" '[ $st -eq 2 ] && [ ! -e "$tmp/x" ]'
mkdir "$tmp/keep"
"$TFGEN" --model "$tmp/unsettled.model" --figures "$tmp/keep/y/z" >/dev/null 2>"$tmp/e"
st=$?
cond "a failed run keeps the parents that were there" \
    '[ $st -eq 2 ] && [ -d "$tmp/keep" ] && [ ! -e "$tmp/keep/y" ]'

# --- header numbers as written --------------------------------------------------
"$TFGEN" --points 1 >"$tmp/one.txt"
check "--points 1: '1 frequency at 100 Hz'" grep -q '^# 1 frequency at 100 Hz;' "$tmp/one.txt"
"$TFGEN" --points 1 --fmax 2.5 --response impedance >"$tmp/r1.txt"
check "--response --points 1: '1 frequency at 2.5 Hz'" grep -q '^# 1 frequency at 2.5 Hz;' "$tmp/r1.txt"
"$TFGEN" --sine 15 --tmax 0.5 --dt 0.005 >"$tmp/sine.txt"
check "steps of 0.005 s, as written" grep -q '^# 101 samples t = 0 to 0.5 s in steps of 0.005 s,' "$tmp/sine.txt"
"$TFGEN" --impulse --tmax 0.05 >"$tmp/imp.txt"
check "t = 0 to 0.05 s, as written" grep -q '^# 51 samples t = 0 to 0.05 s in steps of 0.001 s,' "$tmp/imp.txt"
"$TFGEN" --impulse --tmax 100 --dt 0.5 >"$tmp/imp100.txt"
check "t = 0 to 100 s, not 1e+02" grep -q '^# 201 samples t = 0 to 100 s in steps of 0.5 s,' "$tmp/imp100.txt"

"$TFGEN" --sine 7.5,0.1 --tmax 0.01 >"$tmp/sine01.txt"
check "the sine input as written: 7.5 sin(2 pi 0.1 t)" grep -q ' 7.5 sin(2 pi 0.1 t) N ' "$tmp/sine01.txt"
"$TFGEN" --sweep link.L.k=0.1:0.3:3 --output head >"$tmp/sw.txt"
check "the sweep's range as written: 0.1 to 0.3" grep -q 'link.L.k = 0.1 to 0.3, 3 values' "$tmp/sw.txt"

# --- MATLAB coefficients: the shortest decimal that reads back --------------------
# Oracle: Python's repr is the shortest round-tripping decimal (David Gay's
# algorithm); every number must be that one and equal the tsv's 17 digits.
"$TFGEN" --tf --tf-style matlab --output head >"$tmp/m.txt"
"$TFGEN" --tf --format tsv --output head >"$tmp/m.tsv"
if command -v python3 >/dev/null 2>&1; then
    python3 - "$tmp/m.txt" "$tmp/m.tsv" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[2])][1:]
want = {'num': [], 'den': []}
for out, part, power, coeff in rows:
    want[part].append(float(coeff))
bad = 0
for part in ('num', 'den'):
    vec = re.search(part + r' = \[([^\]]*)\];', text).group(1).split()
    got = [float(t.lstrip('-')) * (-1 if t.startswith('-') else 1) for t in vec]
    if got != want[part]:
        print('values differ in', part); bad = 1
    for t in vec:
        r = repr(abs(float(t)))
        if r.endswith('.0'):
            r = r[:-2]
        if r != t.lstrip('-'):
            print('not shortest:', t, 'vs', r); bad = 1
sys.exit(bad)
PY
    check "--tf-style matlab: shortest round-tripping decimals, equal to the tsv" [ $? -eq 0 ]
fi
printf 'units si\nmass m 10\nlink s m ground 1 0.1\nforce m\n' >"$tmp/round.model"
"$TFGEN" --model "$tmp/round.model" --tf --tf-style matlab >"$tmp/round.txt"
check "--tf-style matlab prints 0.1 (1 / 10 kg), not 0.10000000000000001" \
    grep -q '^num = \[0.1\];' "$tmp/round.txt"
# The --help's example of the paper style is what --tf prints for the seat.
ex=$("$TFGEN" --help | sed -n 's/.*paper (default: \([^.]*\.[0-9]* s^22 + [0-9]* s^21\) + .*/\1/p')
check "--help's --tf-style example is the seat's numerator as --tf prints it" \
    sh -c "[ -n '$ex' ] && \"$TFGEN\" --tf --output seat | grep -q 'num: $ex '"
exit 0
