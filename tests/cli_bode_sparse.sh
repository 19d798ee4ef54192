#!/bin/sh
# cli_bode_sparse.sh: the Bode of branched chains of 50, 100 and 200 masses
# (bench/branched.py N 1) at 100 Hz, where the far masses are 700 to 2600 dB
# below the driving point, against 60-digit solves (tests/mp_chain.py,
# values below).  Above 120 states, and where the factored form fails its
# check, the sparse solve answers; the Hessenberg solve printed these ends
# hundreds of dB off.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "sparse --bode of branched chains # skip python3 (bench/branched.py) not installed"
    exit 0
fi

# compare FILE "MASS dB phase ...": each output's dB within 1e-9 relative and
# its phase within 1e-6 degrees modulo 360 at the last row (100 Hz).
compare() {
    awk -F'\t' -v want="$2" '
        NR == 1 { for (c = 2; c <= NF; c++) col[$c] = c }
        { last = $0 }
        END {
            split(last, v, "\t"); n = split(want, w, " ")
            for (i = 1; i <= n; i += 3) {
                db = v[col[w[i] "_mag_db"]]; ph = v[col[w[i] "_phase_deg"]]
                e = (db - w[i + 1]) / w[i + 1]; if (e < 0) e = -e
                d = ph - w[i + 2]; d -= 360 * int(d / 360); if (d > 180) d -= 360; if (d < -180) d += 360
                if (d < 0) d = -d
                if (e > 1e-9 || d > 1e-6) { print w[i], db, ph, "want", w[i + 1], w[i + 2]; bad = 1 }
            }
            exit bad
        }' "$1"
}

for spec in "50 m0 -102.641596601 -173.190256 m25 -325.050910245 5.74800350908 m49 -841.248547085 10.2701438304" \
    "100 m0 -102.004657273 -170.219048199 m50 -746.787159897 -178.367133497 m99 -1596.96347398 -158.166379004" \
    "200 m0 -102.838278352 -171.418877083 m100 -995.291873374 25.9216043858 m199 -2622.61196308 51.8284103328"; do
    set -- $spec
    nm=$1
    shift
    python3 bench/branched.py "$nm" 1 >"$tmp/b$nm.model"
    "$TFGEN" --model "$tmp/b$nm.model" --bode --points 2 --format tsv >"$tmp/b$nm.tsv" 2>"$tmp/e$nm"
    check "--bode of the $nm-mass chain runs: $(head -c 200 "$tmp/e$nm")" [ $? -eq 0 ]
    out=$(compare "$tmp/b$nm.tsv" "$*")
    check "$nm masses at 100 Hz: every output within 1e-9 in dB of 60 digits $out" [ -z "$out" ]
    grep -q "sparse second-order solve" "$tmp/b$nm.tsv" "$tmp/e$nm" 2>/dev/null ||
        "$TFGEN" --model "$tmp/b$nm.model" --bode --points 2 2>&1 | grep -q "sparse second-order solve"
    check "$nm masses: the sparse solve answers" [ $? -eq 0 ]
done
# Up to 120 states the phase stays on the roots' branch.
"$TFGEN" --model "$tmp/b50.model" --bode --points 3 >"$tmp/b50.txt" 2>&1
check "50 masses: the phase anchored by the factored form's roots" \
    grep -q "phase on the branch of the factored form's continuous phase" "$tmp/b50.txt"
# Below DBL_MIN (1e-308, -6153.05 dB) a double has fewer significant bits
# the smaller it is: the 500-mass chain's end is subnormal from about
# 81.5 Hz, and at 96 Hz it was printed as -6466.12 dB, the gain of the
# smallest subnormal, 4.9e-324.  Such a cell is left empty and said so;
# the other outputs and the normal values are printed (at 80 Hz, within
# 1e-9 of a 60-digit solve: tests/mp_chain.py, -6114.58137906 dB and
# -129.522508606 degrees); so in a transmissibility table.
python3 bench/branched.py 500 1 >"$tmp/b500.model"
"$TFGEN" --model "$tmp/b500.model" --bode --format tsv -o "$tmp/b500.tsv" 2>"$tmp/e500"
status=$?
[ "$status" -eq 0 ] && grep -q "'m499' is below 1e-308 m/N (-6150 dB), or the solve's value it is made of is, beyond the digits of a double, at [0-9]* of 500 frequencies from 82.3819 Hz: those cells are empty" "$tmp/e500"
checked "500 masses: the default Bode is written, m499 empty where below 1e-308, with a note"
out=$(awk -F'\t' 'NR == 1 { for (c = 2; c <= NF; c++) col[$c] = c; next }
    { g = $col["m499_mag_db"]; p = $col["m499_phase_deg"]
      if ((g == "") != (p == "")) print "half-empty", $1
      if (g == "") { if ($1 < 81.5) print "empty below 81.5 Hz", $1; e++ }
      else if (g + 0 < -6153.06) print "subnormal printed", $1, g
      if ($col["m0_mag_db"] == "" || $col["m250_mag_db"] == "") print "other output empty", $1 }
    END { if (e < 10) print "only", e, "empty" }' "$tmp/b500.tsv")
check "500 masses: m499 empty exactly above about 81.5 Hz, no gain below -6153.06 dB, m0 and m250 full $out" [ -z "$out" ]
for f in 90 96; do
    "$TFGEN" --model "$tmp/b500.model" --bode --fmin $f --fmax $f --points 1 --format tsv \
        >"$tmp/s$f.tsv" 2>"$tmp/s$f.err"
    status=$?
    [ "$status" -eq 0 ] && [ "$(tail -1 "$tmp/s$f.tsv" | cut -f6,7)" = "	" ] &&
        grep -q "'m499' is below 1e-308" "$tmp/s$f.err"
    checked "500 masses at $f Hz: m499 below 1e-308 is an empty cell, not a subnormal's gain"
done
"$TFGEN" --model "$tmp/b500.model" --bode --fmin 80 --fmax 80 --points 1 --format tsv >"$tmp/s80.tsv" 2>/dev/null
printf 'freq_hz\tm499_mag_db\tm499_phase_deg\n' >"$tmp/s80c.tsv"
tail -1 "$tmp/s80.tsv" | cut -f1,6,7 >>"$tmp/s80c.tsv"
out=$(compare "$tmp/s80c.tsv" "m499 -6114.58137906 -129.522508606")
check "500 masses at 80 Hz: m499 at -6114.6 dB within 1e-9 of 60 digits $out" [ -z "$out" ]
# Under valgrind (tests/memcheck.sh) the 500-frequency --response and its
# peak search are left out: minutes there.
if [ "${TFGEN_MEMCHECK:-0}" = 1 ]; then
    ok "500 masses: the transmissibility table and its peaks # skip under valgrind"
else
    "$TFGEN" --model "$tmp/b500.model" --response transmissibility --format tsv >"$tmp/t500.tsv" \
        2>"$tmp/t500.err"
    status=$?
    out=$(awk -F'\t' 'NR == 1 { for (c = 2; c <= NF; c++) col[$c] = c; next }
        { m = $col["transmissibility_m499_mag"]
          if (m == "") { if ($1 < 81.5) print "empty below 81.5 Hz", $1; e++ }
          else if (m + 0 < 2.2250738585072014e-308) print "below DBL_MIN printed", $1, m }
        END { if (e < 10) print "only", e, "empty" }' "$tmp/t500.tsv")
    [ "$status" -eq 0 ] && [ -z "$out" ] &&
        grep -q "transmissibility_m499: below 1e-308 (-6150 dB), or the response it is made of is, beyond the digits of a double, at [0-9]* of 500 frequencies from 82.3819 Hz: those cells are empty" "$tmp/t500.err"
    checked "500 masses: the transmissibility table is written, m499 empty where below 1e-308 $out"
    # A peak search over that range leaves out the frequencies without a value
    # and says so, instead of failing the report.
    "$TFGEN" --model "$tmp/b500.model" --response-peaks transmissibility --format text \
        >"$tmp/rp500.txt" 2>&1
    status=$?
    [ "$status" -eq 0 ] && grep -q "transmissibility_m499: [0-9]* search frequencies from .* Hz without a value (below 1e-308" "$tmp/rp500.txt" &&
        [ "$(grep -c "transmissibility.*m499" "$tmp/rp500.txt")" -gt 10 ]
    checked "500 masses: --response-peaks transmissibility runs, the frequencies below 1e-308 left out with a note"
fi
exit 0
