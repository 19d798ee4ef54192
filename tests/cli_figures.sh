#!/bin/sh
# cli_figures.sh: tfgen --figures regenerates the committed plots/ scripts and
# scripts byte for byte and their data to 1e-9, and (where gnuplot is
# installed) every script renders to PNG, PDF and SVG without one line of
# warning or error.  The data are byte for byte on a CPU whose OpenBLAS
# kernels are the ones they were written with; another kernel (AVX-512's,
# say) or valgrind's emulated CPU rounds the 16th-17th digits differently.
. "$(dirname "$0")/clilib.sh"

# --- reproducibility: the committed plots/ are what tfgen writes -----------
if "$TFGEN" --figures "$tmp/plots" >"$tmp/stdout" 2>"$tmp/stderr" && [ ! -s "$tmp/stderr" ] &&
    grep -q "files written to $tmp/plots/" "$tmp/stdout"; then
    ok "--figures DIR writes the figures, silently on stderr"
else
    notok "--figures DIR (stderr: $(cat "$tmp/stderr"))"
fi
# same_numbers A B: the files have the same lines and words, numbers equal
# to 1e-9 (relative above 1, absolute below).  Another libm or BLAS kernel
# (or valgrind's CPU) changes the 16th-17th digits of the data, nothing else.
same_numbers() {
    awk -v other="$2" '
        function num(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
        {
            if ((getline line < other) <= 0) exit 1
            nb = split(line, b, " ")
            if (nb != NF) exit 1
            for (i = 1; i <= NF; i++) {
                if ($i == b[i]) continue
                if (!num($i) || !num(b[i])) exit 1
                d = $i - b[i]; if (d < 0) d = -d
                s = $i < 0 ? -$i : $i
                if (d > 1e-9 * (s > 1 ? s : 1)) exit 1
            }
        }
        END { if ((getline line < other) > 0) exit 1 }' "$1"
}
committed=0
for f in plots/*.gp plots/*.dat; do
    [ -f "$f" ] || continue
    committed=$((committed + 1))
    b=$(basename "$f")
    if cmp -s "$f" "$tmp/plots/$b"; then
        ok "plots/$b reproduced byte for byte"
    elif [ "${f%.dat}" != "$f" ] && same_numbers "$f" "$tmp/plots/$b"; then
        ok "plots/$b reproduced to 1e-9 (this CPU's kernels round the last digits differently)"
    else
        notok "plots/$b differs from what tfgen --figures writes now (rerun make figures)"
    fi
done
written=$(ls "$tmp/plots" | grep -c '\.\(gp\|dat\)$')
if [ "$committed" -ge 7 ] && [ "$written" -eq "$committed" ]; then
    ok "every written script and data file is committed ($written)"
else
    notok "written $written scripts and data files, committed $committed"
fi
for s in fig20_bode fig20_bode_printed fig21_seat_tf fig22_head_tf fig23_lumbar_tf; do
    if [ -f "plots/$s.png" ]; then ok "plots/$s.png is committed"; else notok "plots/$s.png missing"; fi
done

# --- the other spellings of the directory, and a rerun ----------------------
mkdir "$tmp/a" "$tmp/b"
"$TFGEN" --figures="$tmp/a/p" >/dev/null 2>&1
(cd "$tmp/b" && "$TFGEN" --figures >/dev/null 2>&1)
if diff -r "$tmp/plots" "$tmp/a/p" >/dev/null && diff -r "$tmp/plots" "$tmp/b/plots" >/dev/null; then
    ok "--figures=DIR and --figures (default plots/) write the same files"
else
    notok "--figures=DIR or the default directory differ"
fi
"$TFGEN" --figures "$tmp/a/p" >/dev/null 2>&1
if diff -r "$tmp/plots" "$tmp/a/p" >/dev/null && [ -z "$(ls "$tmp/a/p" | grep tmp)" ]; then
    ok "a rerun over existing files is identical and leaves no temporary file"
else
    notok "a rerun differs or left a temporary file"
fi

# --- errors: one line, exit 2, nothing written ------------------------------
: >"$tmp/file"
"$TFGEN" --figures "$tmp/file/sub" >"$tmp/stdout" 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] &&
    grep -q "cannot create directory '$tmp/file/sub'" "$tmp/stderr"; then
    ok "a directory that cannot be made: one-line message, exit 2"
else
    notok "bad directory (status $status, stderr: $(cat "$tmp/stderr"))"
fi
printf 'units si\nmass m 1\nlink s m ground 100 0\nforce m\n' >"$tmp/undamped.model"
"$TFGEN" --model "$tmp/undamped.model" --figures "$tmp/u" >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 0 ] && [ -s "$tmp/u/fig20_bode.gp" ] &&
    grep -q "^tfgen: note: --figures: output 'm': 1 peak not marked, the first near 1.58422 Hz: .*(an undamped mode)" \
        "$tmp/stderr"; then
    ok "an undamped model is drawn, its unbounded peak unmarked with a note"
else
    notok "undamped model figures (status $status, stderr: $(cat "$tmp/stderr"))"
fi
# A model whose figures cannot be made (the poles of the typeset transfer
# functions cannot be settled: a chain on a damper alone beside stiff
# springs): one message, exit 2, no directory left.
printf 'units si\nmass m0 2.6015\nmass m1 65.1014\nmass m2 0.00239134\nmass m3 0.00509932\nlink l0 m0 m1 0.0205032 0\nlink l1 m1 m2 2.42706e+06 61.6643\nlink l2 m2 m3 3.28386 0\nlink l3 m3 ground 0 0.000214189\nforce m0\n' \
    >"$tmp/rough.model"
"$TFGEN" --model "$tmp/rough.model" --figures "$tmp/u2" >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && [ ! -e "$tmp/u2" ]; then
    ok "a model that cannot be drawn: one message, exit 2, no directory left"
else
    notok "unsettled model figures (status $status, stderr: $(cat "$tmp/stderr"))"
fi
"$TFGEN" --figures "$tmp/c" -o "$tmp/x" >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 2 ] && grep -q -- "-o does not apply" "$tmp/stderr" && [ ! -e "$tmp/c" ]; then
    ok "--figures with -o is refused"
else
    notok "--figures with -o (status $status)"
fi
"$TFGEN" --figures "$tmp/d" "$tmp/e" >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 2 ] && grep -q "unexpected argument" "$tmp/stderr" && [ ! -e "$tmp/d" ]; then
    ok "--figures with two directories is refused"
else
    notok "--figures with two directories (status $status)"
fi

# --- the scripts against the data ------------------------------------------
if grep -q '^if (!exists("term")) term = "pngcairo"' "$tmp/plots/fig20_bode.gp" &&
    grep -q '^if (!exists("printed")) printed = 0' "$tmp/plots/fig20_bode.gp" &&
    grep -q '"fig20_bode.dat"' "$tmp/plots/fig20_bode.gp" &&
    ! grep -q "$tmp" "$tmp/plots/fig20_bode.gp"; then
    ok "fig20_bode.gp: term and printed variables, relative data paths"
else
    notok "fig20_bode.gp header or data paths"
fi
# The automatic range is 1 to 1e5 rad/s for the paper model (a decade beyond
# its poles, 14.2 to 7423 rad/s, and zeros); --fmin/--fmax (Hz) override it.
"$TFGEN" --figures "$tmp/r" --fmin 0.5 --fmax 50 >/dev/null 2>&1
if grep -qx 'set xrange \[1:100000\]' "$tmp/plots/fig20_bode.gp" &&
    grep -qx 'set xrange \[3.1415926535897931:314.15926535897933\]' "$tmp/r/fig20_bode.gp" &&
    awk '!/^#/ { n++; if ($1 < 3.14159265 || $1 > 314.159266) bad = 1 } END { exit bad || n < 500 }' \
        "$tmp/r/fig20_bode.dat"; then
    ok "fig20 range: automatic 1-1e5 rad/s, or --fmin/--fmax"
else
    notok "fig20 range: $(grep xrange "$tmp/plots/fig20_bode.gp" "$tmp/r/fig20_bode.gp")"
fi
# Figure numbers: the paper's for the outputs it prints, the next free ones
# for the others.
"$TFGEN" --figures "$tmp/nums" --output head,pelvis,thorax >/dev/null 2>&1
if [ "$(cd "$tmp/nums" && ls *_tf.gp | tr '\n' ' ')" = \
    "fig21_pelvis_tf.gp fig22_head_tf.gp fig23_thorax_tf.gp " ]; then
    ok "transfer-function figures keep the paper's numbers (head is 22)"
else
    notok "figure numbers: $(ls "$tmp/nums")"
fi
# The peak in the data file is --peaks' peak.
want=$("$TFGEN" --peaks --format tsv | awk -F'\t' 'NR == 2 { print $4 }')
got=$(awk '!/^#/ { print $1; exit }' "$tmp/plots/fig20_peaks.dat")
if [ -n "$want" ] && [ "$want" = "$got" ]; then
    ok "fig20_peaks.dat holds the --peaks peak ($got rad/s)"
else
    notok "fig20_peaks.dat peak '$got' is not --peaks' '$want'"
fi
# The typeset seat numerator leads with the paper's 0.067 s^22 and the
# denominator ends in exactly s^2 (no s^1, s^0 terms).
if grep -qF '"0.067 s^{22} + 1148 s^{21} + 7.3×10^{6} s^{20}' "$tmp/plots/fig21_seat_tf.gp" &&
    grep -qF '+ 3×10^{45} s^{2}"' "$tmp/plots/fig21_seat_tf.gp" &&
    grep -qF '+ 6.0×10^{14} s^{20}' "$tmp/plots/fig21_seat_tf.gp" &&
    grep -qF '+ 1.411×10^{43} s + 2.5×10^{43}"' "$tmp/plots/fig22_head_tf.gp" &&
    ! grep -qF '10^{34} s"' "$tmp/plots/fig21_seat_tf.gp"; then
    ok "fig21/22: the paper's leading terms and digits, exact trailing s^2"
else
    notok "fig21/22 typeset terms"
fi

# --- rendering ---------------------------------------------------------------
if command -v gnuplot >/dev/null 2>&1; then
    for s in "$tmp"/plots/*.gp; do
        b=$(basename "$s" .gp)
        for t in pngcairo pdfcairo svg; do
            ext=${t%cairo}
            [ "$t" = svg ] && ext=svg
            (cd "$tmp/plots" && gnuplot -e "term=\"$t\"" "$b.gp") >"$tmp/gp.out" 2>&1
            status=$?
            if [ "$status" -eq 0 ] && [ ! -s "$tmp/gp.out" ] && [ -s "$tmp/plots/$b.$ext" ]; then
                ok "gnuplot $b.gp renders $t silently"
            else
                notok "gnuplot $b.gp $t (status $status): $(head -c 300 "$tmp/gp.out")"
            fi
        done
    done
    (cd "$tmp/plots" && gnuplot -e 'printed=1' fig20_bode.gp) >"$tmp/gp.out" 2>&1
    if [ $? -eq 0 ] && [ ! -s "$tmp/gp.out" ] && [ -s "$tmp/plots/fig20_bode_printed.png" ]; then
        ok "fig20_bode.gp printed=1 overlays the printed forms (fig20_bode_printed.png)"
    else
        notok "fig20_bode.gp printed=1: $(head -c 300 "$tmp/gp.out")"
    fi
    (cd "$tmp/plots" && gnuplot -e 'term="dumb"' fig20_bode.gp) >"$tmp/gp.out" 2>&1
    if [ $? -ne 0 ] && grep -q "term must be pngcairo, pdfcairo or svg" "$tmp/gp.out"; then
        ok "an unknown terminal is refused by the script"
    else
        notok "term=dumb was not refused"
    fi
else
    echo "ok - # SKIP gnuplot not installed (apt-get install gnuplot-nox)"
fi
