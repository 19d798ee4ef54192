#!/bin/sh
# cli_study.sh: end-to-end tests of the response functions (--response,
# --response-peaks), parameter studies (--set, --sweep), --plot and
# --equations: known answers, agreement between reports, and bad input.
. "$(dirname "$0")/clilib.sh"

# bad NAME MESSAGE OPTIONS...: exit 2, one stderr line containing MESSAGE,
# nothing on stdout and no -o file.
bad() {
    name=$1 msg=$2
    shift 2
    rm -f "$tmp/out.txt"
    "$TFGEN" -o "$tmp/out.txt" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    if [ "$status" -eq 2 ] && grep -qF -- "$msg" "$tmp/stderr" && [ ! -e "$tmp/out.txt" ] &&
        [ ! -s "$tmp/stdout" ] && [ "$(grep -c '^tfgen: ' "$tmp/stderr")" -eq 1 ]; then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(head -n 1 "$tmp/stderr"))"
    fi
}

# close FILE COLUMN WANT TOL: every data row's COLUMN (tsv, header line 1)
# is within TOL (relative) of WANT.
close() {
    awk -F '\t' -v col="$2" -v want="$3" -v tol="$4" '
        NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
        { d = $c - want; if (d < 0) d = -d; if (!(c && d <= tol * (want < 0 ? -want : want))) bad = 1; rows++ }
        END { exit !(c && rows > 0 && !bad) }' "$1"
}

# --- response functions -----------------------------------------------------
printf 'mass m 3.1416\nforce m\n' >"$tmp/free.model"
"$TFGEN" --model "$tmp/free.model" --response apparent-mass,impedance --points 7 --format tsv \
    >"$tmp/free.tsv"
check "--response columns" sh -c "head -n 1 '$tmp/free.tsv' | grep -qx 'freq_hz	apparent_mass_mag	apparent_mass_phase_deg	apparent_mass_re	apparent_mass_im	impedance_mag	impedance_phase_deg	impedance_re	impedance_im'"
check "apparent mass of a free mass is its mass" close "$tmp/free.tsv" apparent_mass_mag 3.1416 1e-14
check "apparent mass of a free mass: phase 0" sh -c "awk -F '\t' 'NR > 1 && (\$3 > 1e-12 || \$3 < -1e-12) { exit 1 }' '$tmp/free.tsv'"
check "impedance of a free mass: phase 90" close "$tmp/free.tsv" impedance_phase_deg 90 1e-13
check "--response: 7 rows" sh -c "[ \$(wc -l <'$tmp/free.tsv') -eq 8 ]"

# Peaks of the paper model's functions against a dense-grid search (numpy,
# 200001 log-spaced points, 0.1 to 100 Hz, 50-digit-free double precision):
# apparent mass 1.89756 Hz 268.28785 kg, body 1.91911 Hz 259.77034 kg,
# impedance 2.01273 Hz 3297.07424 N s/m, head 1.92322 Hz 2.55233.  The grid
# spacing there is 6.6e-5 Hz, so the frequencies agree to 1e-4 relative.
"$TFGEN" --response-peaks apparent-mass,body-apparent-mass,impedance,transmissibility --output head \
    --format tsv >"$tmp/rp.tsv"
peak() { awk -F '\t' -v fn="$1" -v tg="$2" '$1 == fn && $2 == tg { print $3, $4 }' "$tmp/rp.tsv"; }
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= tol * m) }'; }
set -- $(peak apparent-mass seat)
check "apparent-mass peak frequency" near "$1" 1.89756 1e-4
check "apparent-mass peak value" near "$2" 268.28785 1e-6
set -- $(peak body-apparent-mass seat)
check "body-apparent-mass peak" near "$1" 1.91911 1e-4
set -- $(peak impedance seat)
check "impedance peak" near "$1" 2.01273 1e-4
set -- $(peak transmissibility head)
check "seat-to-head transmissibility peak" near "$1" 1.92322 1e-4
check "seat-to-head transmissibility peak value" near "$2" 2.55233 1e-6
check "one peak per function" sh -c "[ \$(wc -l <'$tmp/rp.tsv') -eq 5 ]"

bad "--response unknown function" "--response: expected a comma-separated list" --response mass
bad "--response repeated" "--response: 'impedance' listed twice" --response impedance,impedance
bad "--response empty item" "--response: expected" --response impedance,
bad "--response body of a lone mass" "has no link to another mass" --model "$tmp/free.model" \
    --response body-apparent-mass
bad "--response-peaks and --bode" "only one report per run" --response-peaks impedance --bode
bad "--plot without a study" "--plot: only with --response, --sweep, --step, --signal or --psd" --bode --plot "$tmp/p"
"$TFGEN" --response impedance --plot "$tmp/no/such" >/dev/null 2>"$tmp/stderr"
check "--plot creates missing parents, as --figures does" \
    sh -c "[ $? -eq 0 ] && [ -s '$tmp/no/such/response_impedance.gp' ]"
printf 'mass a 1.5\nmass b 2.5\nlink l a b 100 0\nforce a\n' >"$tmp/undamped.model"
"$TFGEN" --model "$tmp/undamped.model" --response-peaks apparent-mass --fmax 10 >"$tmp/undp.txt"
[ $? -eq 0 ] && grep -q "^# apparent_mass: unbounded at 1.00658424 Hz, an undamped zero" "$tmp/undp.txt"
checked "--response-peaks: an undamped body's unbounded peak is a note, not a refusal"
"$TFGEN" --model "$tmp/undamped.model" --response apparent-mass --fmax 10 >"$tmp/und.txt"
check "--response: an unbounded peak is a note" grep -q "^# apparent_mass: unbounded at 1.00658424 Hz" "$tmp/und.txt"
bad "--response-peaks on one frequency" "at least 2 frequencies" --response-peaks impedance --points 1
"$TFGEN" --response impedance --points 1 --fmax 2 --format tsv >"$tmp/one.tsv"
check "--response on one frequency: a table without a peak search" sh -c "[ \$(wc -l <'$tmp/one.tsv') -eq 2 ]"

# --- --set and --sweep --------------------------------------------------------
# --set mass.seat=12 fails --check-paper
# exactly as the Table 1 model does, apart from the line naming the model.
"$TFGEN" --set mass.seat=12 --check-paper >"$tmp/cp1" 2>"$tmp/cp1.err"
s1=$?
"$TFGEN" --model data/seated12-table1.model --check-paper >"$tmp/cp2" 2>"$tmp/cp2.err"
s2=$?
[ "$s1" -eq 1 ] && [ "$s2" -eq 1 ]
checked "--set mass.seat=12 --check-paper exits 1 as the Table 1 model"
grep -v '^# model ' "$tmp/cp1" >"$tmp/cp1.body"
grep -v '^# model ' "$tmp/cp2" >"$tmp/cp2.body"
check "--set mass.seat=12 --check-paper: same report" cmp -s "$tmp/cp1.body" "$tmp/cp2.body"
check "--set mass.seat=12 --check-paper: same message" cmp -s "$tmp/cp1.err" "$tmp/cp2.err"
check "--check-paper reports differences" grep -q differ "$tmp/cp1.body"

bad "--set unknown mass" "mass.sat=12: unknown mass 'sat'" --set mass.sat=12
bad "--set unknown link" "link.Q.k=1: unknown link 'Q' (links: L, " --set link.Q.k=1
bad "--set bad value" "link.L.c=4O: expected a number" --set link.L.c=4O
bad "--set bad name" "'seat=12': expected mass.NAME=KG" --set seat=12
bad "--sweep syntax" "--sweep link.L.k=1:2: expected NAME=FROM:TO:N" --sweep link.L.k=1:2
bad "--sweep N" "--sweep link.L.k=1:2:0: N must be 1 to" --sweep link.L.k=1:2:0
bad "--sweep log of 0" "a log sweep needs FROM, TO > 0" --sweep link.L.k=0:2:3:log
bad "--sweep unknown parameter" "unknown link 'Q'" --sweep link.Q.k=1:2:3
bad "--sweep invalid value" "--sweep mass.seat at -5: mass.seat=-5: a mass must be > 0 kg" \
    --sweep mass.seat=-5:5:3

# A sweep row is the --set model's --peaks row: same peak, same gain.
"$TFGEN" --sweep link.L.k=2000:3000:3 --quantity acc --output head --format tsv >"$tmp/sw.tsv"
check "--sweep columns" sh -c "head -n 1 '$tmp/sw.tsv' | grep -qx 'value	output	peak	f_hz	mag_db	w_rad_s'"
check "--sweep: one head peak per value" sh -c "[ \$(wc -l <'$tmp/sw.tsv') -eq 4 ]"
for v in 2000 2500 3000; do
    "$TFGEN" --set link.L.k=$v --quantity acc --output head --peaks --fmin 0.1 --fmax 100 \
        --format tsv >"$tmp/pk.tsv"
    set -- $(awk -F '\t' 'NR == 2 { print $2, $3 }' "$tmp/pk.tsv")
    set -- "$1" "$2" $(awk -F '\t' -v v=$v '$1 == v { print $4, $5 }' "$tmp/sw.tsv")
    check "--sweep at link.L.k=$v equals --set --peaks (frequency)" near "$3" "$1" 1e-9
    check "--sweep at link.L.k=$v equals --set --peaks (gain)" near "$4" "$2" 1e-12
done
# Stiffer seat link, higher head resonance.
check "--sweep: head peak rises with link.L.k" awk -F '\t' 'NR > 2 && $4 <= last { exit 1 } { last = $4 }' "$tmp/sw.tsv"

# --- figures ------------------------------------------------------------------
"$TFGEN" --sweep mass.seat=10:20:3 --quantity acc --plot "$tmp/p" >/dev/null &&
    "$TFGEN" --response apparent-mass,transmissibility --plot "$tmp/p" >/dev/null
check "--plot writes scripts and data" sh -c "cd '$tmp/p' && [ -s sweep.gp ] && [ -s sweep.dat ] && [ -s response_apparent_mass.gp ] && [ -s response_transmissibility.dat ] && [ -z \"\$(ls | grep tmp)\" ]"
if command -v gnuplot >/dev/null 2>&1; then
    check "gnuplot renders the figures" sh -c "cd '$tmp/p' && gnuplot sweep.gp response_apparent_mass.gp response_transmissibility.gp 2>'$tmp/gp.err' && [ -s sweep.png ] && [ -s response_transmissibility.png ] && [ ! -s '$tmp/gp.err' ]"
else
    ok "gnuplot renders the figures # SKIP gnuplot not installed"
fi

# --- equations ----------------------------------------------------------------
printf 'mass s 2.5\nmass a 1.25\nlink top s a 100 2\nlink g a ground 7 0\nforce s\n' >"$tmp/two.model"
"$TFGEN" --model "$tmp/two.model" --equations -o "$tmp/eq.txt"
check "--equations: seat equation" grep -qxF "    z1'' = 1/m1 (f - Btop z1' - Ktop z1 + Btop z2' + Ktop z2)" "$tmp/eq.txt"
check "--equations: body equation" grep -qxF "    z2'' = 1/m2 (Btop z1' + Ktop z1 - Btop z2' - (Ktop + Kg) z2)" "$tmp/eq.txt"
check "--equations: numbers" grep -qxF "  z2'' = 1/1.25 (2 z1' + 100 z1 - 2 z2' - 107 z2)" "$tmp/eq.txt"
"$TFGEN" --equations=latex >"$tmp/eq.tex"
check "--equations=latex: a document" sh -c "head -n 2 '$tmp/eq.tex' | grep -q documentclass && tail -n 1 '$tmp/eq.tex' | grep -qx '.end{document}'"
check "--equations=latex: corrected pelvis term" grep -qF 'B_{A} \dot{z}_{3} + K_{A} z_{3}' "$tmp/eq.tex"
bad "--equations style" "--equations: expected text or latex, got 'pdf'" --equations=pdf
bad "--equations with --format" "--format does not apply to --equations" --equations --format json
