#!/bin/sh
# cli_plots.sh: the figures of --figures and --plot read right for any model,
# not only the paper's: titles and footnotes, legends outside the data, peak
# labels apart, no script for empty data, and every script written renders
# in gnuplot without a word of warning (where gnuplot is installed).
. "$(dirname "$0")/clilib.sh"

# A two-mass chain on a spring to ground, a floating trunk with two branches,
# and a user's model that happens to name its masses as the paper does.
printf 'units si\nmass m1 1.25\nmass m2 0.8\nlink k1 m1 ground 1000 3\nlink k2 m1 m2 700 1.2\nforce m1\noutput m1 m2\n' \
    >"$tmp/chain2.model"
printf 'units si\nmass trunk 12.5\nmass upper_arm 2.2\nmass leg 3.4\nlink shoulder trunk upper_arm 2400 18\nlink hip trunk leg 5200 40\nforce trunk\noutput trunk upper_arm leg\n' \
    >"$tmp/branch3.model"
printf 'units si\nmass seat 10\nmass head 5\nlink cushion seat ground 30000 300\nlink neck seat head 20000 100\nforce seat\noutput seat head\n' \
    >"$tmp/seathead.model"

# Names of the longest length a model allows (63 characters).
n1=lower_lumbar_spine_segment_with_intervertebral_disc_l4_l5_ab
n2=head_and_neck_assembly_including_cervical_vertebrae_c1_c7_abcd
printf 'units si\nmass %s 10\nmass %s 5\nlink cushion %s ground 30000 300\nlink neck %s %s 20000 100\nforce %s\noutput %s %s\n' \
    "$n1" "$n2" "$n1" "$n1" "$n2" "$n1" "$n1" "$n2" >"$tmp/long.model"

run() { "$TFGEN" "$@" >"$tmp/out" 2>"$tmp/err"; }
check "--figures of the paper model" run --figures "$tmp/paper"
check "--figures of a two-mass chain" run --model "$tmp/chain2.model" --figures "$tmp/chain2"
check "--figures of a branched model" run --model "$tmp/branch3.model" --figures "$tmp/branch3"
check "--figures of a user model with masses seat and head" \
    run --model "$tmp/seathead.model" --figures "$tmp/seathead"
check "--figures of a model with 63-character names" run --model "$tmp/long.model" --figures "$tmp/long"
check "--figures of the paper model, pelvis" run --figures "$tmp/pelvis" --output pelvis,head

# --- titles and footnotes --------------------------------------------------
if grep -q 'per unit force at mass m1"' "$tmp/chain2/fig20_bode.gp" &&
    grep -q 'per unit force F at mass m1"' "$tmp/chain2/fig21_m1_tf.gp" &&
    grep -q 'title "F(t) at mass m1"' "$tmp/chain2/time_impulse_m2_pos.gp" &&
    ! grep -q 'at the m1' "$tmp"/chain2/*.gp; then
    ok "a user model's figures say 'at mass m1', never 'at the m1'"
else
    notok "a user model's titles: $(grep -h 'at the\|at mass' "$tmp"/chain2/*.gp | head -3)"
fi
if ! grep -q 'digits the paper prints' "$tmp/chain2/fig21_m1_tf.gp" &&
    grep -q 'rounded to 4 significant digits\.' "$tmp/chain2/fig21_m1_tf.gp" &&
    ! grep -q 'digits the paper prints' "$tmp/seathead/fig22_head_tf.gp" &&
    [ ! -e "$tmp/seathead/fig20_printed.dat" ] &&
    grep -q 'rounded to 4 significant digits\.' "$tmp/pelvis/fig21_pelvis_tf.gp" &&
    grep -q 'rounded to the digits the paper prints\.' "$tmp/pelvis/fig22_head_tf.gp" &&
    grep -q 'rounded to the digits the paper prints\.' "$tmp/paper/fig21_seat_tf.gp"; then
    ok "the paper's digits and footnote only for the paper's model's printed outputs"
else
    notok "paper footnote: $(grep -h 'Coefficients' "$tmp/chain2/fig21_m1_tf.gp" "$tmp/seathead/fig22_head_tf.gp" | cut -c1-160)"
fi
# Titles that would be cut at the canvas's edges leave names out (the
# legends keep them); the mode panels widen for the names beside them.
if grep -qx 'set multiplot title "Bode diagram: displacement per unit force" font sprintf(",%d", fs + 2)' \
    "$tmp/long/fig20_bode.gp" &&
    grep -q '^set multiplot title "Sinusoidal wave input signal and the corresponding position" ' \
        "$tmp/long/time_sine_${n2}_pos.gp" &&
    grep -q "title \"$(echo "$n2" | sed 's/_/\\\\\\\\_/g') (z_{2})\"" "$tmp/long/time_sine_${n2}_pos.gp" &&
    grep -q '^    set terminal pngcairo enhanced size 2[0-9][0-9][0-9],' "$tmp/long/modes.gp" &&
    grep -q 'at mass seat"' "$tmp/paper/fig20_bode.gp"; then
    ok "63-character names: shorter titles, the names in the legends, wider mode panels"
else
    notok "long names: $(grep -h 'multiplot title' "$tmp/long/fig20_bode.gp" "$tmp/long/modes.gp")"
fi
# The chain's denominator is monic: (s^2 ...)(s^2 ...) has a leading 1.
if grep -q '^set label "s^{4} + ' "$tmp/chain2/fig21_m1_tf.gp" &&
    ! grep -q '1\.000* s^{4}' "$tmp/chain2/fig21_m1_tf.gp" &&
    grep -q '^set label "s^{24} + 17250 s^{23}' "$tmp/paper/fig21_seat_tf.gp"; then
    ok "a monic denominator is written s^4, not 1.000 s^4"
else
    notok "monic denominator: $(grep 's^{4}' "$tmp/chain2/fig21_m1_tf.gp")"
fi
# Mode panels: one number of decimals for every elastic mode, an x label.
for d in paper chain2 branch3; do
    decs=$(sed -n 's/^set title "Mode [0-9]*: \([0-9.]*\) Hz"$/\1/p' "$tmp/$d/modes.gp" |
        awk '{ n = index($1, "."); print n ? length($1) - n : 0 }' | sort -u | tr '\n' ' ')
    if [ "$(echo "$decs" | wc -w)" -eq 1 ] && grep -q '^set xlabel "relative displacement' "$tmp/$d/modes.gp"; then
        ok "$d modes.gp: every mode title with $decs decimals, the x axis labelled"
    else
        notok "$d modes.gp: decimals '$decs' or no x label"
    fi
done
if grep -q '^set title "Mode 2: 3.97 Hz"$' "$tmp/paper/modes.gp" &&
    grep -q '^set title "Mode 12: 100.29 Hz"$' "$tmp/paper/modes.gp"; then
    ok "paper modes: 3.97 Hz to 100.29 Hz, two decimals"
else
    notok "paper mode titles: $(grep '^set title' "$tmp/paper/modes.gp" | tr '\n' ' ')"
fi

# --- legends outside the data ----------------------------------------------
# Every legend is placed at a screen point above the top margin of the panel
# it belongs to (the next `set tmargin`), never inside a panel.
legends_outside() {
    awk '
        /set key/ && !/at screen/ && !/unset/ { bad = 1 }
        /set key at screen/ { split($0, a, "at screen "); split(a[2], b, "[, ]"); key = b[2]; have = 1 }
        /set tmargin at screen/ && have { split($0, a, "at screen "); if (a[2] + 0 >= key) bad = 1; have = 0 }
        END { exit bad }' "$1"
}
bad=""
for s in "$tmp"/paper/*.gp "$tmp"/chain2/*.gp "$tmp"/branch3/*.gp; do
    case $s in */modes.gp | *_tf.gp) continue ;; esac
    legends_outside "$s" || bad="$bad $(basename "$s")"
done
if [ -z "$bad" ]; then
    ok "every legend of the Bode and time figures sits above its panel"
else
    notok "legends inside a panel:$bad"
fi
# Peak labels: the chain's two resonances are peaks of both outputs, 0.1%
# and 0.8% apart: one black label each, naming both frequencies.  The
# branched model's three peaks (31.11, 38.91, 46.9 rad/s) are 7% to 20%
# apart: three labels, stacked.  Labels are 0.86 x 12 px a character wide on
# a 0.85 x 1400 px panel and a 1.55 x 12 px line high: no two boxes may meet.
labels_apart() {
    awk -v want="$2" -v cw="$(echo | awk '{ print 0.86 * 12 / (0.85 * 1400) }')" '
        $0 == "if (printed) {" { started = 1 }
        $0 == "} else {" && started { done = 1 }
        done || !started { next }
        index($0, "    set tmargin at screen ") == 1 { top = substr($0, 26) + 0 }
        index($0, "    set label ") == 1 {
            n++
            t = substr($0, index($0, "\"") + 1)
            len[n] = index(t, "\"") - 1
            t = substr(t, index(t, "at graph ") + 9)
            x[n] = t + 0
            y[n] = substr(t, index(t, "graph ") + 6) + 0
        }
        END {
            lh = 1.55 * 12 / ((top - 0.54) * 1100)
            if (n < want) exit 1
            for (i = 1; i <= n; i++) {
                if (y[i] > 0.995) exit 1
                for (j = i + 1; j <= n; j++) {
                    dy = y[i] - y[j]; if (dy < 0) dy = -dy
                    if (x[i] < x[j] + cw * len[j] && x[j] < x[i] + cw * len[i] && dy < 0.999 * lh) exit 1
                }
            }
        }' "$1"
}
check "chain2 fig20: the peak labels never overlap and stay inside" labels_apart "$tmp/chain2/fig20_bode.gp" 2
check "branch3 fig20: the three peak labels never overlap and stay inside" labels_apart "$tmp/branch3/fig20_bode.gp" 3
if grep -q '^    set label 1 "42.79–43.13 rad/s" .* tc rgb "#000000"' "$tmp/chain2/fig20_bode.gp" &&
    grep -q '^    set label 2 "19.38–19.4 rad/s" .* tc rgb "#000000"' "$tmp/chain2/fig20_bode.gp" &&
    [ "$(grep -c '^    set label' "$tmp/branch3/fig20_bode.gp")" -eq 6 ]; then
    ok "peaks of several outputs at one frequency share a label naming their span"
else
    notok "shared peak labels: $(grep '^    set label' "$tmp/chain2/fig20_bode.gp" | cut -c1-60)"
fi
if grep -q '^    set arrow [0-9]* from .* nohead' "$tmp/branch3/fig20_bode.gp"; then
    ok "a stacked peak label gets a leader line to its peak"
else
    notok "no leader line in branch3 fig20_bode.gp"
fi

# --- --plot: the same style, words not markup --------------------------------
check "--response --plot of the paper model" run --response \
    apparent-mass,body-apparent-mass,impedance,transmissibility --output head,lumbar --plot "$tmp/study"
check "--sweep --plot of the paper model" run --sweep mass.seat=5:50:10:log --output head,lumbar \
    --quantity acc --plot "$tmp/study"
check "--response --plot of a user model" run --model "$tmp/branch3.model" --response \
    apparent-mass,body-apparent-mass,impedance,transmissibility --output upper_arm,leg --plot "$tmp/ustudy"
check "--sweep --plot of a user model (linear)" run --model "$tmp/branch3.model" \
    --sweep link.hip.k=3000:8000:6 --quantity acc --plot "$tmp/ustudy"
check "--sweep --plot of one value" run --sweep mass.seat=15:15:1:log --quantity acc --plot "$tmp/one"
if grep -q '^set ylabel "Apparent mass of the body (kg)"' "$tmp/study/response_body_apparent_mass.gp" &&
    grep -q 'title "body apparent mass"' "$tmp/study/response_body_apparent_mass.gp" &&
    ! grep -q '_{\|title "body_apparent_mass"\|noenhanced' "$tmp/study/response_body_apparent_mass.gp" &&
    grep -q '^set xlabel "Mass of seat (kg)"' "$tmp/study/sweep.gp" &&
    grep -q '^set xlabel "Stiffness k of link hip (N/m)"' "$tmp/ustudy/sweep.gp" &&
    grep -q 'title "upper\\\\_arm"' "$tmp/ustudy/response_transmissibility.gp"; then
    ok "--plot labels and legends in words, names escaped, no raw markup"
else
    notok "--plot labels: $(grep -h 'ylabel\|xlabel' "$tmp/study/response_body_apparent_mass.gp" "$tmp/study/sweep.gp" | tr '\n' ' ')"
fi
if grep -q 'set terminal pngcairo enhanced size 1400,1100 font "DejaVu Sans,14"' "$tmp/study/sweep.gp" &&
    grep -q 'set terminal pngcairo enhanced size 1400,1100 font "DejaVu Sans,14"' "$tmp/paper/fig20_bode.gp" &&
    grep -q '^set lmargin at screen 0.11$' "$tmp/study/response_impedance.gp" &&
    grep -q '^set lmargin at screen 0.11$' "$tmp/paper/fig20_bode.gp" &&
    grep -q '"#0072BD"' "$tmp/study/response_transmissibility.gp" &&
    grep -q '"#D95319"' "$tmp/study/response_transmissibility.gp"; then
    ok "--plot figures share --figures' canvas, font, fixed margins and palette"
else
    notok "--plot style differs from --figures"
fi

# --- no script for empty data -------------------------------------------------
# The free body's head displacement falls from 0 Hz: no interior peak at any
# seat mass, so there is nothing to draw.
"$TFGEN" --sweep mass.seat=5:50:10:log --output head --plot "$tmp/empty" >"$tmp/out" 2>"$tmp/err"
status=$?
if [ "$status" -eq 0 ] && [ ! -s "$tmp/err" ] && [ ! -e "$tmp/empty" ] &&
    grep -qx "# figure: no output has a peak of its displacement gain in range at any value: nothing to draw, no sweep.gp written to $tmp/empty" "$tmp/out"; then
    ok "an empty sweep writes no sweep.gp (not even the directory) and its note says why"
else
    notok "empty sweep (status $status): $(grep figure "$tmp/out") $(ls "$tmp/empty" 2>&1)"
fi
mkdir "$tmp/keep"
"$TFGEN" --sweep mass.seat=5:50:10:log --output head --plot "$tmp/keep" --format json >"$tmp/out" 2>&1
if [ -d "$tmp/keep" ] && [ -z "$(ls "$tmp/keep")" ] && grep -q 'nothing to draw, no sweep.gp written' "$tmp/out"; then
    ok "an empty sweep into an existing directory leaves it empty; json notes say why"
else
    notok "empty sweep into an existing directory: $(ls "$tmp/keep")"
fi
# The tour's sweep example (doc/tour.md) draws something: rows and a script.
ex=$(sed -n 's/^\$ tfgen \(--sweep mass.seat=[^>#]*--plot\) [a-z]* .*/\1/p' doc/tour.md)
# shellcheck disable=SC2086
if [ -n "$ex" ] && "$TFGEN" $ex "$tmp/readme" >"$tmp/out" 2>&1 &&
    [ "$(grep -c '^ *[0-9]' "$tmp/out")" -ge 10 ] && [ -s "$tmp/readme/sweep.gp" ]; then
    ok "the tour's --sweep --plot example has rows and writes sweep.gp"
else
    notok "tour sweep example '$ex': $(head -c 300 "$tmp/out")"
fi
# One output with peaks and one without: only the first is drawn.
check "--sweep --plot with one output without peaks" run --sweep mass.seat=5:50:4:log --output head,seat \
    --plot "$tmp/half"
if grep -q 'title "seat"' "$tmp/half/sweep.gp" && ! grep -q 'title "head"' "$tmp/half/sweep.gp"; then
    ok "an output without peaks is left out of the sweep figure"
else
    notok "sweep figure with an empty output: $(grep title "$tmp/half/sweep.gp")"
fi

# --- every script renders silently --------------------------------------------
if command -v gnuplot >/dev/null 2>&1; then
    for d in paper chain2 branch3 seathead long study ustudy one half readme; do
        fails=""
        count=0
        for s in "$tmp/$d"/*.gp; do
            b=$(basename "$s" .gp)
            count=$((count + 1))
            (cd "$tmp/$d" && gnuplot -e 'term="pngcairo"' "$b.gp") >"$tmp/gp.out" 2>&1
            if [ $? -ne 0 ] || [ -s "$tmp/gp.out" ] || [ ! -s "$tmp/$d/$b.png" ]; then
                fails="$fails $b: $(head -c 200 "$tmp/gp.out")"
            fi
        done
        if [ -f "$tmp/$d/fig20_bode.gp" ]; then
            (cd "$tmp/$d" && gnuplot -e 'printed=1' fig20_bode.gp) >"$tmp/gp.out" 2>&1
            [ $? -ne 0 ] || [ -s "$tmp/gp.out" ] && fails="$fails printed=1: $(head -c 200 "$tmp/gp.out")"
        fi
        if [ "$count" -gt 0 ] && [ -z "$fails" ]; then
            ok "$d: all $count scripts render to PNG without a message"
        else
            notok "$d ($count scripts):$fails"
        fi
    done
else
    echo "ok - # SKIP gnuplot not installed (apt-get install gnuplot-nox)"
fi
