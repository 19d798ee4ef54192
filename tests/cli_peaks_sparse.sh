#!/bin/sh
# cli_peaks_sparse.sh: --peaks of branched chains answered by the sparse solve:
# every maximum a fine-grid search of the Bode table finds above -300 dB is
# reported (tests/finegrid_peaks.py), and a model whose high frequencies
# underflow gets a note, not a failed report.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "sparse --peaks against a fine-grid search # skip python3 not installed"
    exit 0
fi
python3 bench/branched.py 30 5 >"$tmp/b30.model"
python3 bench/branched.py 200 1 >"$tmp/b200.model"

"$TFGEN" --model "$tmp/b30.model" --peaks >"$tmp/p30.txt" 2>&1
check "--peaks of a 30-mass chain runs" [ $? -eq 0 ]
check "and says the sparse solve answered" grep -q '^# gain and slope by the sparse' "$tmp/p30.txt"
check "its range and detail come from the poles alone" \
    grep -q 'automatic: a decade beyond the poles)' "$tmp/p30.txt"

# The nearest poles the report prints come from the undamped modes,
# iterated on s^2 M + s B + K (zpk_modal.c): each within 1e-14 of its
# modulus of the 30-digit eigenvalues of the state matrix (tests/mp_poles.py;
# dgeevx of A gave 1.7e-13 here).
if python3 -c 'import mpmath' 2>/dev/null; then
    "$TFGEN" --model "$tmp/b30.model" --peaks --format tsv >"$tmp/p30.tsv" 2>/dev/null &&
        MPDPS=30 python3 tests/mp_poles.py "$tmp/b30.model" >"$tmp/p30.exact"
    check "--peaks of the 30-mass chain and its 30-digit poles" [ $? -eq 0 ]
    python3 - "$tmp/p30.tsv" "$tmp/p30.exact" >"$tmp/p30.cmp" 2>&1 <<'PY'
import sys
rows = [r.split("\t") for r in open(sys.argv[1]).read().split("\n") if r]
col = {c: i for i, c in enumerate(rows[0])}
exact = [complex(*map(float, l.split())) for l in open(sys.argv[2]) if l.strip()]
worst = 0.0
for r in rows[1:]:
    p = complex(float(r[col["pole_re"]]), float(r[col["pole_im"]]))
    q = min(exact, key=lambda e: abs(e - p))
    worst = max(worst, abs(p - q) / abs(q))
print("%d poles, worst %.2g" % (len(rows) - 1, worst))
sys.exit(0 if len(rows) > 10 and worst <= 1e-14 else 1)
PY
    check "its printed poles are the exact ones to 1e-14: $(cat "$tmp/p30.cmp")" [ $? -eq 0 ]
else
    ok "printed poles against 30-digit eigenvalues # skip python3-mpmath not installed"
fi

finegrid "30 masses" tests/finegrid_peaks.py "$tmp/b30.model"

# A 157-mass chain whose far end has a shoulder of 0.003 dB at 0.3178 Hz
# (-119 dB), between a zero's notch and a resonance: 33 detail points a pole
# missed it; the deepened grid (tf_peaks_deepen) halves the intervals whose
# slope changes too fast to be resolved, and finds it.
python3 bench/branched.py 157 1 >"$tmp/b157.model"
finegrid "157 masses" tests/finegrid_peaks.py "$tmp/b157.model"
"$TFGEN" --model "$tmp/b157.model" --peaks --fmin 0.01 --fmax 1000 --format tsv \
    >"$tmp/p157.tsv" 2>/dev/null
check "with the shoulder at 0.31777 Hz among them" \
    grep -q "^m156	0\.31777[0-9]*	-119\.278" "$tmp/p157.tsv"

# The 200-mass chain's far end is below a double's range above about 220 Hz:
# those frequencies are noted and the report succeeds.
"$TFGEN" --model "$tmp/b200.model" --peaks --format json >"$tmp/p200.json" 2>"$tmp/e200"
check "--peaks of a 200-mass chain succeeds: $(head -c 200 "$tmp/e200")" [ $? -eq 0 ]
check "with peaks of all three outputs" \
    [ "$(grep -o '^  \["m[0-9]*"' "$tmp/p200.json" | sort -u | wc -l)" -eq 3 ]
check "and a note for the frequencies without a gain" \
    grep -q "output 'm199': the gain could not be evaluated at [0-9]* of the frequencies" \
    "$tmp/p200.json"

# --sweep searches each value as --peaks does: its rows at k = 2345.6 are
# --peaks' of the model with that k, on the same range and grid.
"$TFGEN" --model "$tmp/b30.model" --sweep link.l7.k=1234.5:2345.6:2 --fmin 0.05 --fmax 200 \
    --format tsv >"$tmp/sweep.tsv" 2>"$tmp/esweep"
check "--sweep of the 30-mass chain runs: $(head -c 200 "$tmp/esweep")" [ $? -eq 0 ]
"$TFGEN" --model "$tmp/b30.model" --set link.l7.k=2345.6 --peaks --fmin 0.05 --fmax 200 \
    --format tsv >"$tmp/at.tsv" 2>/dev/null
awk -F'\t' 'NR > 1 { print $1, $2, $3 }' "$tmp/at.tsv" >"$tmp/want"
awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
             $1 == 2345.6 { print $c["output"], $c["f_hz"], $c["mag_db"] }' "$tmp/sweep.tsv" \
    >"$tmp/got"
check "and its peaks at one value are --peaks' there ($(wc -l <"$tmp/want") peaks)" \
    cmp -s "$tmp/want" "$tmp/got"
