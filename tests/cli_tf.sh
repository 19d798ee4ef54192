#!/bin/sh
# cli_tf.sh: end-to-end tests of --poles, --zeros, --zpk, --tf and --check-paper.
. "$(dirname "$0")/clilib.sh"

# cond NAME 'SHELL CONDITION': passes when the condition (evaluated) holds.
cond() {
    if eval "$2"; then ok "$1"; else notok "$1"; fi
}

# --- --check-paper ---------------------------------------------------------
# From another directory: the printed coefficients are compiled in.
(cd "$tmp" && "$TFGEN" --check-paper >"$tmp/check.txt" 2>"$tmp/check.err")
status=$?
if [ "$status" -eq 0 ] && [ ! -s "$tmp/check.err" ] &&
    [ "$(tail -n 1 "$tmp/check.txt")" = "# 137 coefficients: 131 match, 6 round-off in the paper, 0 differ" ]; then
    ok "--check-paper on the built-in model: 131 match, 6 round-off, exit 0"
else
    notok "--check-paper on the built-in model (status $status: $(tail -n 1 "$tmp/check.txt"))"
fi
check "--check-paper names the printed round-off and why" \
    grep -qF "# round-off: Figure 22 den s^1: paper prints 2.8e34; exact value 0: double pole at s = 0" "$tmp/check.txt"
rows=$(grep -v '^#' "$tmp/check.txt" | awk '$7 == "round-off" { r++ } $7 == "match" { m++ } END { print m + 0, r + 0 }')
check "--check-paper rows: 131 with status match, 6 round-off (dens s^1 and s^0)" [ "$rows" = "131 6" ]
"$TFGEN" --model data/seated12.model --check-paper --format tsv >"$tmp/check.tsv" 2>"$tmp/check.err"
status=$?
cond "--check-paper --format tsv: header, 137 rows, exit 0" \
    '[ "$status" -eq 0 ] && [ "$(head -n 1 "$tmp/check.tsv")" = "$(printf "figure\toutput\tpart\tpower\tprinted\tcomputed\tstatus")" ] &&
    [ "$(wc -l <"$tmp/check.tsv")" -eq 138 ]'
"$TFGEN" --model data/seated12-table1.model --check-paper >"$tmp/t1.txt" 2>"$tmp/t1.err"
status=$?
if [ "$status" -eq 1 ] && grep -q "^tfgen: check-paper failed: 137 coefficients: .* [1-9][0-9]* differ" "$tmp/t1.err" &&
    grep -qF "# differs: Figure 21 (seat) num s^22: paper prints 0.067, computed 0.0833333" "$tmp/t1.txt" &&
    grep -Eq '^ +21 +seat +num +22 +0.067 +0.0833333333333 +differ$' "$tmp/t1.txt"; then
    ok "--check-paper with Table 1's 12 kg seat: exit 1, the differing rows named"
else
    notok "--check-paper on seated12-table1.model (status $status: $(cat "$tmp/t1.err"))"
fi
printf 'mass seat 15\nmass head 5\nlink a seat head 100 1\nforce seat\n' >"$tmp/nolumbar.model"
"$TFGEN" --model "$tmp/nolumbar.model" --check-paper >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--check-paper on a model without 'lumbar': exit 2, says which mass" \
    '[ "$status" -eq 2 ] && grep -q "Figure 23 shows mass .lumbar., which model .* does not have" "$tmp/err"'

# --- --tf ------------------------------------------------------------------
"$TFGEN" --tf >"$tmp/tf.txt" 2>"$tmp/tf.err"
status=$?
cond "--tf: exit 0, nothing on stderr" '[ "$status" -eq 0 ] && [ ! -s "$tmp/tf.err" ]'
check "--tf: Figure 21 in the paper's style" \
    grep -q '^  num: 0.06667 s^22 + 1148 s^21 + 7.272 x 10^6 s^20 + ' "$tmp/tf.txt"
check "--tf: the denominator ends in exactly s^2" \
    grep -Eq '^  den: s\^24 \+ 17250 s\^23 \+ .* \+ 3.007 x 10\^45 s\^2$' "$tmp/tf.txt"
worst=$(sed -n 's/.*response to \([0-9.e+-]*\) (max relative.*/\1/p' "$tmp/tf.txt" |
    awk 'BEGIN { w = 0 } { if ($1 + 0 > w) w = $1 + 0 } END { print w }')
check "--tf: self-check printed for each output, below 1e-9 for the paper model ($worst)" \
    awk -v w="$worst" -v c="$(grep -c 'self-check' "$tmp/tf.txt")" 'BEGIN { exit !(c == 3 && w > 0 && w < 1e-9) }'
"$TFGEN" --tf --output head --digits 2 >"$tmp/tf2.txt"
check "--digits 2" grep -q '^  num: 2.6 x 10^12 s^17 + 1.1 x 10^16 s^16 + ' "$tmp/tf2.txt"
"$TFGEN" --tf --format tsv >"$tmp/tf.tsv" 2>"$tmp/tf.err"
last=$(awk -F '\t' '$1 == "seat" && $2 == "den" && $3 <= 2 { printf "%s=%s ", $3, $4 }' "$tmp/tf.tsv")
cond "--tf --format tsv: den s^1 and s^0 exactly 0 ($last)" \
    '[ "$(head -n 1 "$tmp/tf.tsv")" = "$(printf "output\tpart\tpower\tcoeff")" ] &&
    echo "$last" | grep -Eq "^2=3.007[0-9]*e\+45 1=0 0=0 \$"'
check "--tf --format tsv: self-check on stderr" grep -q "^tfgen: note: self-check" "$tmp/tf.err"
"$TFGEN" --tf --tf-style matlab --output seat >"$tmp/tf.m"
cond "--tf-style matlab: num = [...]; den = [...];" \
    'grep -Eq "^num = \[0.066666666666666[0-9]* 1148.09[0-9]* " "$tmp/tf.m" &&
    grep -Eq "^den = \[1 17246.[0-9]* .* 0 0\];\$" "$tmp/tf.m"'
"$TFGEN" --tf --tf-style latex --output head >"$tmp/tf.tex"
check "--tf-style latex" grep -q '^\\\[ H_{\\mathrm{head}}(s) = \\frac{2.636 \\times 10^{12} s^{17} + ' "$tmp/tf.tex"
"$TFGEN" --tf --tf-style maple >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--tf-style with a bad name: exit 2" '[ $status -eq 2 ] && grep -q "expected paper, matlab or latex, got .maple." "$tmp/err"'
"$TFGEN" --tf --digits 0 >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--digits 0: exit 2" '[ $status -eq 2 ] && grep -q -- "--digits: expected 1 to 17, got .0." "$tmp/err"'

# An ill-conditioned coefficient form: a long, lightly damped chain.
chain_model 40 1000 0.5 1.i "output m39" >"$tmp/chain.model"
"$TFGEN" --model "$tmp/chain.model" --tf >"$tmp/out" 2>"$tmp/err"
cond "--tf warns when the coefficient form is ill-conditioned (text and stderr)" \
    'grep -q "^# m39: warning: self-check error .* ill-conditioned for this model; use --zpk" "$tmp/out" &&
    grep -q "^tfgen: warning: the coefficient form is ill-conditioned" "$tmp/err"'

# The coefficient form's limit, 120 states (TF_COEFF_MAX_STATES): a chain
# of 60 masses is expanded (with the warning), one of 61 is refused before
# its zeros are computed, as a motion input of the same body is.
chain_model 60 1000 0.5 1.i >"$tmp/c60.model"
chain_model 61 1000 0.5 1.i >"$tmp/c61.model"
"$TFGEN" --model "$tmp/c60.model" --tf --output m0 --format tsv >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--tf of 60 masses (120 states, the limit): exit 0, 121 denominator coefficients" \
    '[ "$status" -eq 0 ] && [ "$(awk -F "\t" "\$2 == \"den\"" "$tmp/out" | wc -l)" -eq 121 ]'
limit="--tf: model '$tmp/c61.model' has 61 masses, 122 states: the coefficient form is limited to 120 states (degree 120)"
"$TFGEN" --model "$tmp/c61.model" --tf >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--tf of 61 masses: one line naming the size and the limit, exit 2, no output" \
    '[ "$status" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ ! -s "$tmp/out" ] &&
    grep -qF "tfgen: $limit, beyond which a double does not hold its coefficients meaningfully" "$tmp/err"'
sed 's/^force m0$/motion ground/' "$tmp/c61.model" >"$tmp/c61m.model"
"$TFGEN" --model "$tmp/c61m.model" --tf --format tsv >"$tmp/out" 2>"$tmp/err"
status=$?
cond "--tf of 61 masses on a moving frame: refused alike, exit 2" \
    '[ "$status" -eq 2 ] && [ ! -s "$tmp/out" ] && grep -qF "has 61 masses, 122 states: the coefficient form is limited to 120 states" "$tmp/err"'
# Within the limit, a coefficient beyond a double is refused, never written
# as inf: 30 masses of 1 to 9 g on 10^12 N/m springs, whose denominator's
# low coefficients pass 1e308 (the text form used to crash on them).
chain_model 30 1e12 50 grams "output m29" >"$tmp/stiff.model"
for fmt in text tsv; do
    "$TFGEN" --model "$tmp/stiff.model" --tf --format $fmt >"$tmp/out" 2>"$tmp/err"
    status=$?
    cond "--tf --format $fmt: a coefficient beyond 1.8e308 is refused (exit 2, no output)" \
        '[ "$status" -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        grep -q "^tfgen: --tf: the denominator: the coefficient of s^[0-9]* of a degree-60 polynomial is beyond the range of a double" "$tmp/err"'
done

# --- --poles, --zeros, --zpk ------------------------------------------------
"$TFGEN" --poles >"$tmp/poles.txt"
check "--poles: the rigid-body note" grep -qx "# 2 poles at s = 0: free-floating body (no link to ground)" "$tmp/poles.txt"
check "--poles: exact zeros first, zeta and tau '-'" \
    [ "$(grep -v '^#' "$tmp/poles.txt" | head -n 2 | awk '{ print $1, $2, $5, $6 }' | sort -u)" = "0 0 - -" ]
"$TFGEN" --poles --format json >"$tmp/poles.json"
check "--poles --format json: null damping at s = 0" grep -q '\[0, 0, 0, 0, null, null\]' "$tmp/poles.json"
"$TFGEN" --poles --format tsv >"$tmp/poles.tsv"
cond "--poles --format tsv: columns re im wn_rad_s f_hz zeta tau_s, sorted by frequency" \
    '[ "$(head -n 1 "$tmp/poles.tsv")" = "$(printf "re\tim\twn_rad_s\tf_hz\tzeta\ttau_s")" ] &&
    awk -F "\t" "NR > 1 { if (\$3 + 0 < last) exit 1; last = \$3 + 0 } NR == 2 && \$5 != \"\" { exit 1 }" "$tmp/poles.tsv"'
printf 'mass a 1.3\nmass b 0.7\nlink g a ground 100 1\nlink d a b 0 2.5\nforce a\noutput b\n' >"$tmp/damper.model"
"$TFGEN" --model "$tmp/damper.model" --poles >"$tmp/out"
check "--poles: a part held by a damper alone has one exact pole at 0, and says so" \
    grep -qx "# 1 pole at s = 0: 1 part held by dampers alone (no spring path to ground), one pole each" "$tmp/out"
"$TFGEN" --model "$tmp/damper.model" --zeros --format tsv >"$tmp/out"
cond "--zeros: a damper alone between force and output gives an exact zero at 0" \
    '[ "$(tail -n +2 "$tmp/out" | tr "\t" " ")" = "b 0 0" ]'
printf 'mass m 2.5\nlink s m ground 1000 3\nforce m\n' >"$tmp/one.model"
"$TFGEN" --model "$tmp/one.model" --zeros --quantity acc --format tsv >"$tmp/z.tsv"
check "--zeros --quantity acc: two exact zeros at 0" \
    [ "$(tail -n +2 "$tmp/z.tsv" | tr '\t' ' ')" = "$(printf 'm 0 0\nm 0 0')" ]
"$TFGEN" --zeros --output head --format tsv >"$tmp/z.tsv"
cond "--zeros: 17 head zeros, the fourfold -5364/365.1 first" \
    '[ "$(tail -n +2 "$tmp/z.tsv" | wc -l)" -eq 17 ] &&
    [ "$(sed -n 2,5p "$tmp/z.tsv" | cut -f2 | cut -c1-13 | sort -u)" = "-14.691865242" ]'
"$TFGEN" --zpk --output lumbar --format csv >"$tmp/zpk.csv"
cond "--zpk: gain, 20 zeros and 24 poles of the lumbar spine" \
    '[ "$(head -n 1 "$tmp/zpk.csv")" = "output,kind,re,im" ] &&
    [ "$(grep -c ",gain," "$tmp/zpk.csv") $(grep -c ",zero," "$tmp/zpk.csv") $(grep -c ",pole," "$tmp/zpk.csv")" = "1 20 24" ]'
"$TFGEN" --poles --zeros >"$tmp/out" 2>"$tmp/err"
status=$?
cond "two reports in one run: exit 2" '[ $status -eq 2 ] && grep -q "only one report per run" "$tmp/err"'
check "--help lists --poles, --zeros, --zpk, --tf, --tf-style, --digits, --check-paper" \
    sh -c "h=\$('$TFGEN' --help); for o in --poles --zeros --zpk --tf --tf-style --digits --check-paper; do echo \"\$h\" | grep -q -- \"\$o\" || exit 1; done"
