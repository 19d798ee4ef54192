#!/bin/sh
# cli_drive_sparse.sh: the Bode of motion inputs by the held body's sparse
# solve against independent high-precision values: random branched chains
# of 20 to 200 masses (bench/branched.py) on a moving frame and driven at a
# middle mass, from 1e-9 Hz to 1e9 Hz, every value against the 50-digit
# dense solve in absolute coordinates of tests/mp_drive.py (committed in
# tests/drive_sparse.exact, made by tests/mk_drive_sparse.sh), including a
# far mass at 100 Hz that the Hessenberg quotient printed 1850 dB too high;
# and a 2000-mass chain on a moving frame and under a force, above the
# dense limit, against a 60-digit recursion (tests/mp_chainrec.py).
. "$(dirname "$0")/clilib.sh"

here=$(cd "$(dirname "$0")" && pwd)
if ! command -v python3 >/dev/null 2>&1; then
    ok "sparse drive --bode # skip python3 (bench/branched.py) not installed"
    exit 0
fi

# model CASE: the case's model on standard output (as mk_drive_sparse.sh).
model() {
    case $1 in
    ground*) python3 "$here/../bench/branched.py" "${1#ground}" 1 | sed 's/^force m0/motion ground/' ;;
    mass*) python3 "$here/../bench/branched.py" "${1#mass}" 2 | sed 's/^force m0/motion m10/' ;;
    esac
}

# close DB PH WANT_DB WANT_PH: gain within 1e-9 relative (8.7e-9 dB) and
# phase within 1e-6 degrees modulo 360.
close() {
    awk -v a="$1" -v p="$2" -v b="$3" -v q="$4" 'BEGIN {
        d = a - b; if (d < 0) d = -d
        e = p - q; e -= 360 * int(e / 360); if (e > 180) e -= 360; if (e < -180) e += 360
        if (e < 0) e = -e
        exit !(d <= 8.7e-9 && e <= 1e-6) }'
}

# The one value refused: the force in link l1 of the chain driven at m10 at
# 1e-9 Hz.  m1's branch hangs from m0, which the fixed frame holds back
# while the support moves 2.5e16 m per m/s^2: z_0 - z_1 is the branch's
# inertial stretch, 2e-16 of z_0 and of z_0 - z_d alike, below the rounding
# of either coordinate system (the Hessenberg quotient printed 87.3 dB
# there, 65 dB above the true 22.4 dB).
refused="mass50 link:l1 1e-9"

# Every (case, frequency) of the table: one single-frequency Bode of the
# outputs listed for it, each compared with its value.
exact="$here/drive_sparse.exact"
bad=0
runs=0
for c in ground20 ground50 ground100 ground200 mass20 mass50 mass100; do
    model "$c" >"$tmp/$c.model"
    for f in $(awk -v c="$c" '$1 == c { print $3 }' "$exact" | sort -u -g); do
        outs=$(awk -v c="$c" -v f="$f" -v r="$refused" '$1 == c && $3 == f && $1 " " $2 " " $3 != r {
            printf "%s%s", s, $2; s = "," }' "$exact")
        runs=$((runs + 1))
        if ! "$TFGEN" --model "$tmp/$c.model" --bode --fmin "$f" --fmax "$f" --points 1 \
            --output "$outs" --format tsv >"$tmp/b.tsv" 2>"$tmp/e"; then
            echo "# $c at $f Hz: $(head -n 1 "$tmp/e")"
            bad=$((bad + 1))
            continue
        fi
        awk -F'\t' 'NR == 1 { for (i = 2; i <= NF; i += 2) n[i] = $i } NR == 2 {
            for (i = 2; i <= NF; i += 2) { sub(/_mag_db$/, "", n[i]); print n[i], $i, $(i + 1) } }' \
            "$tmp/b.tsv" >"$tmp/got"
        while read -r name db ph; do
            want=$(awk -v c="$c" -v f="$f" -v o="$name" '$1 == c && $3 == f { n = $2; gsub(/:/, "_", n); if (n == o) print $4, $5 }' "$exact")
            # shellcheck disable=SC2086
            if ! close "$db" "$ph" $want; then
                echo "# $c $name at $f Hz: $db dB $ph deg, exact $want"
                bad=$((bad + 1))
            fi
        done <"$tmp/got"
    done
done
[ "$bad" -eq 0 ] && [ "$runs" -eq 42 ]
checked "branched chains of 20-200 masses, moving frame and driven mass, 1e-9 Hz to 1e9 Hz: every gain within 1e-9 and phase within 1e-6 degrees of 50 digits ($runs runs)"
set -- $refused
"$TFGEN" --model "$tmp/$1.model" --bode --fmin "$3" --fmax "$3" --points 1 --output "$2" \
    >"$tmp/r.txt" 2>"$tmp/e"
status=$?
[ "$status" -eq 2 ] &&
    [ ! -s "$tmp/r.txt" ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -q "cannot guarantee output '$2'" "$tmp/e"
checked "$1 $2 at $3 Hz: refused with one line, nothing printed"

# The old -799 dB case: the far mass of the 200-mass chain at 100 Hz.
"$TFGEN" --model "$tmp/ground200.model" --bode --fmin 100 --fmax 100 --points 1 --output m199 \
    --format tsv >"$tmp/far.tsv" 2>/dev/null
check "200 masses on a moving frame: m199 at 100 Hz is 1854 dB below what the Hessenberg quotient printed" \
    awk -F'\t' 'NR == 2 { exit !($2 < -2653 && $2 > -2654) }' "$tmp/far.tsv"
"$TFGEN" --model "$tmp/ground50.model" --bode --points 3 >"$tmp/n50" 2>&1
check "50 masses (100 held states): the phase on the factored form's branch" \
    grep -q "certified by its error bound; phase on the branch of the factored form" "$tmp/n50"
"$TFGEN" --model "$tmp/ground200.model" --bode --points 3 >"$tmp/n200" 2>&1
check "200 masses: the phase unwrapped along the grid, and the note says so" \
    grep -q "certified by its error bound; phase unwrapped from the lowest frequency" "$tmp/n200"

# 2000 masses on a moving frame, above the dense limit: the Bode runs,
# against the chain's recursion in 60 digits.
awk -v n=2000 'BEGIN {
    print "units si"
    for (i = 0; i < n; i++) printf "mass c%d %.17g\n", i, 1 + ((i * 37) % 101) / 97
    for (i = 0; i < n; i++) printf "link L%d c%d %s %.17g %.17g\n", i, i, i ? "c" (i - 1) : "ground", 5000 + ((i * 53) % 89) * 31, 3 + ((i * 29) % 83) / 41
    print "motion ground"
}' >"$tmp/c2000.model"
python3 "$here/mp_chainrec.py" 2000 0.001 0.1 1 3 >"$tmp/rec"
bad=0
for f in 0.001 0.1 1 3; do
    if ! "$TFGEN" --model "$tmp/c2000.model" --bode --fmin "$f" --fmax "$f" --points 1 \
        --output c0,c5,rel:c5:c4,link:L5,reaction,c1999 --format tsv >"$tmp/c.tsv" 2>"$tmp/e"; then
        echo "# 2000 masses at $f Hz: $(head -n 1 "$tmp/e")"
        bad=$((bad + 1))
        continue
    fi
    awk -F'\t' 'NR == 2 { for (i = 2; i <= NF; i += 2) print $i, $(i + 1) }' "$tmp/c.tsv" >"$tmp/got"
    awk -v f="$f" '$2 == f { print $3, $4 }' "$tmp/rec" | paste -d' ' "$tmp/got" - >"$tmp/pair"
    [ "$(wc -l <"$tmp/pair")" -eq 6 ] || bad=$((bad + 1))
    while read -r db ph wdb wph; do
        close "$db" "$ph" "$wdb" "$wph" || {
            echo "# 2000 masses at $f Hz: $db $ph, recursion $wdb $wph"
            bad=$((bad + 1))
        }
    done <"$tmp/pair"
done
check "2000 masses on a moving frame: mass, rel, link and reaction within 1e-9 of the 60-digit recursion" \
    [ "$bad" -eq 0 ]
# The same chain, the frame fixed and a force on c0 (the body held at c0,
# divided by its dynamic stiffness there).
sed 's/^motion ground/force c0/' "$tmp/c2000.model" >"$tmp/f2000.model"
python3 "$here/mp_chainrec.py" --force 2000 0.001 0.1 1 3 >"$tmp/rec"
bad=0
for f in 0.001 0.1 1 3; do
    "$TFGEN" --model "$tmp/f2000.model" --bode --fmin "$f" --fmax "$f" --points 1 \
        --output c0,c5,rel:c5:c4,link:L5,c1999 --format tsv >"$tmp/c.tsv" 2>"$tmp/e" ||
        bad=$((bad + 1))
    awk -F'\t' 'NR == 2 { for (i = 2; i <= NF; i += 2) print $i, $(i + 1) }' "$tmp/c.tsv" >"$tmp/got"
    awk -v f="$f" '$2 == f { print $3, $4 }' "$tmp/rec" | paste -d' ' "$tmp/got" - >"$tmp/pair"
    [ "$(wc -l <"$tmp/pair")" -eq 5 ] || bad=$((bad + 1))
    while read -r db ph wdb wph; do
        close "$db" "$ph" "$wdb" "$wph" || bad=$((bad + 1))
    done <"$tmp/pair"
done
check "2000 masses, a force on c0: mass, rel and link within 1e-9 of the 60-digit recursion" \
    [ "$bad" -eq 0 ]
"$TFGEN" --model "$tmp/c2000.model" --poles >/dev/null 2>"$tmp/e"
check "2000 masses: --poles keeps the dense limit's message" \
    grep -q "is limited to 1000 masses" "$tmp/e"
# A 30-mass chain on a moving frame from 1e8 to 1e12 Hz: its far end and
# the far link's stretch fall below 1e-308 (-6153 dB), where a double
# keeps too few bits; those cells are empty, with a note naming the output,
# and the rest of the table is written.  Every cell against the 50-digit
# solve of tests/mp_drive.py: empty exactly where its modulus is below
# DBL_MIN (20 log10 DBL_MIN = -6153.0531 dB), and every printed value
# within 1e-9 of it.
if python3 -c 'import mpmath' 2>/dev/null; then
    awk 'BEGIN { print "units si"
        for (i = 0; i < 30; i++) printf "mass c%d %.4g\n", i, 1 + 0.37 * (i % 5)
        print "link g0 c0 ground 12000 8.5"
        for (i = 1; i < 30; i++) printf "link l%d c%d c%d %d %.3g\n", i, i - 1, i, 9000 + 731 * (i % 7), 4 + 0.9 * (i % 3)
        print "motion ground"; print "output c0 c29 rel:c29:c28 reaction" }' >"$tmp/c30.model"
    "$TFGEN" --model "$tmp/c30.model" --bode --fmin 1e8 --fmax 1e12 --points 9 --format tsv \
        >"$tmp/c30.tsv" 2>"$tmp/c30.err"
    status=$?
    [ "$status" -eq 0 ] &&
        grep -q "'c29' is below 1e-308 m per m/s^2 (-6150 dB), or the solve's value it is made of is, beyond the digits of a double, at 6 of 9 frequencies from 3.16228e+09 Hz: those cells are empty" "$tmp/c30.err" &&
        grep -q "'rel_c29_c28' is below 1e-308 .* at 5 of 9 frequencies from 1e+10 Hz" "$tmp/c30.err"
    checked "a drive's Bode leaves the cells below 1e-308 empty, with a note naming the output"
    python3 "$here/mp_drive.py" "$tmp/c30.model" - - disp \
        $(awk -F'\t' 'NR > 1 { print $1 }' "$tmp/c30.tsv") >"$tmp/c30.mp"
    out=$(awk -F'\t' 'NR == FNR { v[$1 " " $2] = $0; next }
        FNR == 1 { for (c = 2; c <= NF; c += 2) { o = $c; sub(/_mag_db$/, "", o); gsub(/_/, ":", o); name[c] = o }; next }
        { for (c = 2; c <= NF; c += 2) {
            split(v[name[c] " " $1], w, " ")
            if (w[1] == "") { print "no oracle", name[c], $1; continue }
            tiny = w[3] < -6153.0531; cells++
            if (($c == "") != tiny) { print "empty", ($c == ""), "but oracle", w[3], name[c], $1; continue }
            if ($c == "") continue
            d = $c - w[3]; if (d < 0) d = -d
            e = $(c + 1) - w[4]; e -= 360 * int(e / 360); if (e > 180) e -= 360; if (e < -180) e += 360
            if (e < 0) e = -e
            if (d > 8.7e-9 || e > 1e-6) print name[c], $1, $c, $(c + 1), "want", w[3], w[4] } }
        END { if (cells != 36) print "only", cells + 0, "of 36 cells" }' \
        FS=' ' "$tmp/c30.mp" FS='\t' "$tmp/c30.tsv")
    check "that drive's Bode: empty exactly below DBL_MIN, every value within 1e-9 of 50 digits $out" \
        [ -z "$out" ]
    # Its transmissibility to c29 from 1e9 to 1e11 Hz (the acceleration
    # per input acceleration), as a table and as a peak search.
    "$TFGEN" --model "$tmp/c30.model" --output c0,c29 --response transmissibility --fmin 1e9 \
        --fmax 1e11 --points 9 --format tsv >"$tmp/t30.tsv" 2>"$tmp/t30.err"
    status=$?
    [ "$status" -eq 0 ] &&
        grep -q "transmissibility_c29: below 1e-308 (-6150 dB), or the response it is made of is, beyond the digits of a double, at 5 of 9 frequencies from 1e+10 Hz: those cells are empty" "$tmp/t30.err"
    checked "a motion input's transmissibility table leaves the cells below 1e-308 empty, with a note"
    python3 "$here/mp_drive.py" "$tmp/c30.model" - c29 acc \
        $(awk -F'\t' 'NR > 1 { print $1 }' "$tmp/t30.tsv") >"$tmp/t30.mp"
    out=$(awk -F'\t' 'NR == FNR { v[$2] = $3 " " $4; next }
        FNR == 1 { for (c = 2; c <= NF; c++) col[$c] = c; next }
        { split(v[$1], w, " "); g = $col["transmissibility_c29_mag"]; cells++
          tiny = w[1] < -6153.0531
          if ((g == "") != tiny) { print "empty", (g == ""), "but oracle", w[1], "dB at", $1; next }
          if (g == "") next
          d = 20 * log(g) / log(10) - w[1]; if (d < 0) d = -d
          e = $col["transmissibility_c29_phase_deg"] - w[2]; e -= 360 * int(e / 360)
          if (e > 180) e -= 360; if (e < -180) e += 360; if (e < 0) e = -e
          if (d > 8.7e-9 || e > 1e-6) print $1, g, "want", w[1], "dB", w[2] }
        END { if (cells != 9) print "only", cells + 0, "of 9 rows" }' \
        FS=' ' "$tmp/t30.mp" FS='\t' "$tmp/t30.tsv")
    check "that transmissibility: empty exactly below DBL_MIN, every value within 1e-9 of 50 digits $out" \
        [ -z "$out" ]
    "$TFGEN" --model "$tmp/c30.model" --output c0,c29 --response-peaks transmissibility \
        --fmin 1e9 --fmax 1e11 --points 9 >"$tmp/p30.txt" 2>"$tmp/p30.err"
    status=$?
    [ "$status" -eq 0 ] &&
        grep -q "transmissibility_c29: 5 search frequencies from 1e+10 to 1e+11 Hz without a value (below 1e-308" "$tmp/p30.txt"
    checked "its --response-peaks leaves the frequencies below 1e-308 out, with a note"
else
    ok "a drive's cells below 1e-308 # skip python3-mpmath not installed"
fi
exit 0
