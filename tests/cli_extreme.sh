#!/bin/sh
# cli_extreme.sh: --bode and --response at frequencies from 1e-9 Hz to 1e15 Hz
# against 50-digit arithmetic (tests/mp_response.py, an independent assembly
# of (K - w^2 M + j w B) z = f from the model file), for the paper's floating
# model, a grounded chain, a damper-only model and a branched floating tree:
# every printed gain within 1e-9 relative (8.7e-9 dB) and every phase within
# 1e-6 degrees.  A --bode frequency is never refused; a --response one may
# be, with one line and exit status 2, only outside 1e-6 Hz to 1e9 Hz.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_response.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 50-digit comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

cp data/seated12.model "$tmp/seated.model"
cat >"$tmp/grounded.model" <<'EOF'
units si
mass m1 2.345
mass m2 1.2345
mass m3 0.6789
mass m4 0.34567
link a m1 ground 4321 12.34
link b m1 m2 2345.6 3.456
link c m2 m3 1234.5 2.345
link d m3 m4 876.5 1.234
force m1
output m1 m3 m4
EOF
# Dampers alone between the masses and to ground (no spring anywhere), and
# one spring: single eigenvalues at 0 (no rigid-body double pole).
cat >"$tmp/damper.model" <<'EOF'
units si
mass m1 1.789
mass m2 0.9876
mass m3 0.5432
link a m1 ground 0 23.45
link b m1 m2 0 17.89
link c m2 m3 3456.7 2.345
force m1
output m1 m2 m3
EOF
# A floating tree: two branches from m2, one of them two masses long.
cat >"$tmp/branched.model" <<'EOF'
units kgf 9.81
mass m1 7.654
mass m2 3.21
mass m3 1.357
mass m4 0.8642
mass m5 2.468
link a m1 m2 765.4 23.45
link b m2 m3 432.1 5.678
link c m3 m4 321.09 3.21
link d m2 m5 543.2 12.3
force m1
output m1 m4 m5
EOF

freqs="1e-9 1e-6 1e-3 1e3 1e6 1e9 1e15"

# refused STATUS ERRFILE FMIN FMAX: a refusal is fine only as exit 2 with one
# line, and only when the range reaches outside 1e-6 Hz to 1e9 Hz.
refused() {
    inside=$(awk -v a="$3" -v b="$4" 'BEGIN { print (a >= 1e-6 && b <= 1e9) }')
    [ "$1" -eq 2 ] && [ "$(wc -l <"$2")" -eq 1 ] && [ "$inside" -eq 0 ]
}

# compare LABEL EXACT TSV: every row of the --bode table TSV against the
# oracle's lines EXACT: within 8.7e-9 dB and 1e-6 degrees (the phase modulo
# 360, and its branch within 90 degrees of the asymptote -90 n, n from the
# oracle's slope, below 1 Hz and above 1e5 Hz, where every test model's
# phase is within a few degrees of it).
compare() {
    awk -v label="$1" '
        function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
        function abs(x) { return x < 0 ? -x : x }
        FNR == NR { key = $1 " " sprintf("%.6e", $2); db[key] = $3; ph[key] = $4; lo[key] = $5; hi[key] = $6; next }
        FNR == 1 { for (i = 2; i <= NF; i += 2) { name[i] = $i; sub(/_mag_db$/, "", name[i]) } next }
        {
            f = sprintf("%.6e", $1)
            for (i = 2; i <= NF; i += 2) {
                key = name[i] " " f
                if (!(key in db)) { printf "%s: %s at %s Hz: no exact value\n", label, name[i], $1; bad++; continue }
                if (abs($i - db[key]) > 8.7e-9) { printf "%s: %s at %s Hz: %.12g dB, exact %.12g dB\n", label, name[i], $1, $i, db[key]; bad++ }
                g = $(i + 1)
                if (abs(wrap(g - ph[key])) > 1e-6) { printf "%s: %s at %s Hz: phase %.12g, exact %.12g (mod 360)\n", label, name[i], $1, g, ph[key]; bad++ }
                asym = ($1 + 0 < 1) ? -90 * lo[key] : ($1 + 0 > 1e5) ? -90 * hi[key] : ""
                if (asym != "" && abs(g - asym) > 90) { printf "%s: %s at %s Hz: phase %.12g on the wrong branch (asymptote %g)\n", label, name[i], $1, g, asym; bad++ }
            }
        }
        END { exit bad > 0 }' "$2" "$3"
}

# --bode: single frequencies and two decade grids, one oracle call for all.
for m in seated grounded damper branched; do
    for q in disp acc; do
        runs=""
        for r in $freqs "1e-6:1e9:16" "1e-9:1e15:25"; do
            case $r in *:*) ;; *) r="$r:$r:1" ;; esac
            runs="$runs $r"
        done
        : >"$tmp/allf"
        i=0
        for r in $runs; do
            i=$((i + 1))
            set -- $(echo "$r" | tr ':' ' ')
            if "$TFGEN" --model "$tmp/$m.model" --quantity "$q" --fmin "$1" --fmax "$2" \
                --points "$3" --format tsv >"$tmp/b$i.tsv" 2>"$tmp/e$i"; then
                echo 0 >"$tmp/s$i"
                awk -F'\t' 'NR > 1 { print $1 }' "$tmp/b$i.tsv" >>"$tmp/allf"
            else
                echo $? >"$tmp/s$i"
            fi
        done
        # shellcheck disable=SC2046
        python3 "$oracle" "$tmp/$m.model" "$q" $(sort -u "$tmp/allf") >"$tmp/exact" ||
            notok "$m $q: the oracle failed"
        i=0
        for r in $runs; do
            i=$((i + 1))
            set -- $(echo "$r" | tr ':' ' ')
            label="$m $q --bode on $1..$2 Hz ($3 points)"
            # Every frequency is answered, a single one too (its factored
            # form is checked over the decade around it).
            if [ "$(cat "$tmp/s$i")" -ne 0 ]; then
                notok "$label: exit $(cat "$tmp/s$i"): $(head -n 2 "$tmp/e$i" | tr '\n' ';')"
            elif compare "$label" "$tmp/exact" "$tmp/b$i.tsv" >"$tmp/diff"; then
                ok "$label"
            else
                notok "$label: $(head -n 3 "$tmp/diff" | tr '\n' ';')"
            fi
        done
    done
done

# --response at each frequency: every function's magnitude within 1e-9
# relative, its phase within 1e-6 degrees (modulo 360), re and im within
# 1e-9 of the magnitude.
for m in seated grounded damper branched; do
    : >"$tmp/allf"
    for f in $freqs; do
        if "$TFGEN" --model "$tmp/$m.model" --response \
            apparent-mass,body-apparent-mass,impedance,transmissibility --fmin "$f" --fmax "$f" \
            --points 1 --format tsv >"$tmp/r$f.tsv" 2>"$tmp/e$f"; then
            echo 0 >"$tmp/s$f"
            awk -F'\t' 'NR == 2 { print $1 }' "$tmp/r$f.tsv" >>"$tmp/allf"
        else
            echo $? >"$tmp/s$f"
        fi
    done
    # shellcheck disable=SC2046
    python3 "$oracle" "$tmp/$m.model" response $(cat "$tmp/allf") >"$tmp/exact" ||
        notok "$m --response: the oracle failed"
    for f in $freqs; do
        label="$m --response at $f Hz"
        if [ "$(cat "$tmp/s$f")" -ne 0 ]; then
            if refused "$(cat "$tmp/s$f")" "$tmp/e$f" "$f" "$f"; then
                ok "$label: refused ($(cat "$tmp/e$f"))"
            else
                notok "$label: exit $(cat "$tmp/s$f"): $(head -n 2 "$tmp/e$f" | tr '\n' ';')"
            fi
            continue
        fi
        if awk -v label="$label" '
            function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
            function abs(x) { return x < 0 ? -x : x }
            FNR == NR {
                if (FNR == 1) for (i = 1; i <= NF; i++) col[$i] = i
                else { split($0, v, "\t"); f = sprintf("%.6e", $1) }
                next
            }
            sprintf("%.6e", $2) == f {
                name = $1; seen++
                if (!((name "_mag") in col)) { printf "%s: no column %s_mag\n", label, name; bad++; next }
                mag = v[col[name "_mag"]]; ph = v[col[name "_phase_deg"]]
                re = v[col[name "_re"]]; im = v[col[name "_im"]]
                if (abs(mag - $3) > 1e-9 * $3) { printf "%s: %s %.15g, exact %.15g\n", label, name, mag, $3; bad++ }
                if (abs(wrap(ph - $4)) > 1e-6) { printf "%s: %s phase %.12g, exact %.12g\n", label, name, ph, $4; bad++ }
                if (abs(re - $5) > 1e-9 * $3 || abs(im - $6) > 1e-9 * $3) { printf "%s: %s %.15g%+.15gj, exact %.15g%+.15gj\n", label, name, re, im, $5, $6; bad++ }
            }
            END { if (!seen) { printf "%s: no exact values\n", label; bad++ } exit bad > 0 }' \
            "$tmp/r$f.tsv" "$tmp/exact" >"$tmp/diff"; then
            ok "$label"
        else
            notok "$label: $(head -n 3 "$tmp/diff" | tr '\n' ';')"
        fi
    done
done

# --peaks over 1e-9 to 1e15 Hz: the same peaks as over the automatic range
# (nothing spurious from the ends), each at the 50-digit maximum of |H|:
# frequency within 1e-9 relative, gain within 8.7e-9 dB.
for m in seated grounded damper branched; do
    for q in disp acc; do
        label="$m $q --peaks on 1e-9..1e15 Hz"
        if ! "$TFGEN" --model "$tmp/$m.model" --quantity "$q" --peaks --fmin 1e-9 --fmax 1e15 \
            --format tsv >"$tmp/p.tsv" 2>"$tmp/err" ||
            ! "$TFGEN" --model "$tmp/$m.model" --quantity "$q" --peaks --format tsv \
                >"$tmp/pa.tsv" 2>>"$tmp/err"; then
            notok "$label: $(head -n 2 "$tmp/err" | tr '\n' ';')"
            continue
        fi
        np=$(($(wc -l <"$tmp/p.tsv") - 1))
        if [ "$np" -ne $(($(wc -l <"$tmp/pa.tsv") - 1)) ] || [ "$np" -eq 0 ]; then
            notok "$label: $np peaks, $(($(wc -l <"$tmp/pa.tsv") - 1)) over the automatic range"
            continue
        fi
        # shellcheck disable=SC2046
        python3 "$oracle" "$tmp/$m.model" "$q" --peak \
            $(awk -F'\t' 'NR > 1 { print $1, $2 }' "$tmp/p.tsv") >"$tmp/exact" ||
            notok "$label: the oracle failed"
        # exact: OUTPUT F0 F_PEAK DB_PEAK, then the row's mag_db
        if awk -F'\t' 'NR > 1 { print $3 }' "$tmp/p.tsv" | paste "$tmp/exact" - |
            awk -v label="$label" '
                function abs(x) { return x < 0 ? -x : x }
                { d = $2 / $3 - 1; e = $5 - $4
                  if (abs(d) > 1e-9 || abs(e) > 8.7e-9) { printf "%s: %s at %s Hz %s dB, exact %s Hz %s dB\n", label, $1, $2, $5, $3, $4; bad++ } }
                END { exit bad > 0 }' >"$tmp/diff"; then
            ok "$label ($np peaks)"
        else
            notok "$label: $(head -n 3 "$tmp/diff" | tr '\n' ';')"
        fi
    done
done
