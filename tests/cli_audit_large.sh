#!/bin/sh
# cli_audit_large.sh: --bode of chains and random branched models (bench/branched.py)
# under a force and on a moving frame, with outputs of every kind, against
# tests/mp_sparse.py (a sparse elimination in 30 to 45 digits with an
# unbounded exponent, no code or method of tfgen's), 1e-9 relative, and
# every empty cell a value below DBL_MIN (tests/cmp_bode.py).  The first
# case is a 22-mass chain under a force at 1e11 to 1e15 Hz, where the far
# mass's acceleration and the far link's force are 1e-290 to 1e-306: the
# held body's value per unit force, below DBL_MIN, was multiplied back up
# by w^2 or k + jw c and printed 0.29 dB (3.4 %) off, or left empty.
. "$(dirname "$0")/clilib.sh"

here=$(cd "$(dirname "$0")" && pwd)
if ! command -v python3 >/dev/null 2>&1 || ! python3 -c 'import mpmath' 2>/dev/null; then
    ok "audit of large models # skip python3 with mpmath not installed"
    exit 0
fi

# against NAME MODEL MPDPS TFGEN_ARGS...: the --bode table (tsv) of MODEL
# with TFGEN_ARGS against mp_sparse.py at its frequencies, the input and
# outputs and quantity read back from the arguments (- for the model's);
# with cmp_mode=solve-tiny, empty cells pass (tests/cmp_bode.py).
against() {
    name=$1 file=$2 dps=$3
    shift 3
    inp=- outs=- q=disp
    a=
    for a in "$@"; do
        case $prev in
        --input) inp=$a ;;
        --output) outs=$a ;;
        --quantity) q=$a ;;
        esac
        prev=$a
    done
    prev=
    if ! "$TFGEN" --model "$file" --bode --format tsv "$@" -o "$tmp/t.tsv" 2>"$tmp/t.err"; then
        notok "$name (tfgen: $(cat "$tmp/t.err"))"
        return
    fi
    freqs=$(awk 'NR > 1 { print $1 }' "$tmp/t.tsv")
    # shellcheck disable=SC2086
    MPDPS=$dps python3 "$here/mp_sparse.py" "$file" "$inp" "$outs" "$q" $freqs \
        >"$tmp/r.txt" 2>/dev/null &&
        python3 "$here/cmp_bode.py" "$tmp/t.tsv" "$tmp/r.txt" 1e-9 ${cmp_mode:-} >"$tmp/c.txt"
    st=$?
    sed 's/^/# /' "$tmp/c.txt"
    [ $st -eq 0 ] && ok "$name" || notok "$name"
}

# The 22-mass chain (k 5000 N/m, c 10 N s/m, masses 1.i kg) under a force
# on m0: far values near DBL_MIN at high frequency.
chain_model 22 5000 10 1.i "output m0 m21 link:l21 rel:m21:m0" >"$tmp/c22.model"
against "22-mass chain, acceleration, 1e11 to 1e15 Hz" "$tmp/c22.model" 30 \
    --quantity acc --fmin 1e11 --fmax 1e15 --points 13
against "22-mass chain, displacement, 1e11 to 1e15 Hz" "$tmp/c22.model" 30 \
    --fmin 1e11 --fmax 1e15 --points 13
against "22-mass chain, velocity, 1e-9 to 1e15 Hz" "$tmp/c22.model" 45 \
    --quantity vel --fmin 1e-9 --fmax 1e15 --points 25

# The same chain's masses alone take the force's own solve, whose far
# displacement is below DBL_MIN from 4.6e13 Hz where its acceleration
# (1e-285 to 1e-306 m/s^2/N) is not: those cells are left empty, and the
# note says it is the solve's value that is out of range.
chain_model 22 5000 10 1.i "output m0 m21" >"$tmp/c22m.model"
cmp_mode=solve-tiny against "22-mass chain, masses only, acceleration" "$tmp/c22m.model" 30 \
    --quantity acc --fmin 1e11 --fmax 1e15 --points 13
grep -q "'m21' is below 1e-308 m/s^2/N (-6150 dB), or the solve's value it is made of is, beyond the digits of a double, at 5 of 13 frequencies from 4.64159e+13 Hz: those cells are empty" "$tmp/t.err"
checked "22-mass chain, masses only: the note names the solve's value"

# A 61-mass branched chain (above the 120 states of the dense paths) under
# a force and on a moving frame, every output kind, 1e-5 to 1e15 Hz.
python3 "$here/../bench/branched.py" 61 2 >"$tmp/b61.model"
against "61-mass branched chain, force, every output kind, acceleration" "$tmp/b61.model" 45 \
    --output m0,m30,m60,rel:m60:m59,link:l60,reaction --quantity acc \
    --fmin 1e-5 --fmax 1e15 --points 21
against "61-mass branched chain, moving frame, every output kind" "$tmp/b61.model" 45 \
    --input motion:ground --output m0,m30,m60,rel:m60:m0,link:l60,reaction \
    --fmin 1e-9 --fmax 1e15 --points 25

# 2000 masses: a few seconds of mpmath a frequency, too slow under valgrind.
if [ "${TFGEN_MEMCHECK:-0}" = 1 ]; then
    ok "2000-mass branched chain # skip under valgrind"
else
    python3 "$here/../bench/branched.py" 2000 3 >"$tmp/b2000.model"
    against "2000-mass branched chain, force, velocity" "$tmp/b2000.model" 30 \
        --output m0,m1000,m1999,link:l1999,reaction --quantity vel \
        --fmin 1e-5 --fmax 1e15 --points 5
    against "2000-mass branched chain, driven at m1000" "$tmp/b2000.model" 30 \
        --input motion:m1000 --output m0,m1999,link:l1000 --quantity acc \
        --fmin 1e-3 --fmax 1e15 --points 4
fi

# modes_against NAME MODEL: --modes' frequencies against the 50-digit
# eigenvalues of tests/mp_drive.py, 1e-9 relative.  dsygv alone is off by
# eps w^2_max / w^2 (modes.c): 2.9e-3 in both models' first mode.
modes_against() {
    "$TFGEN" --model "$2" --modes --format tsv 2>/dev/null | awk -F'\t' 'NR > 1 { print $2 }' >"$tmp/md.txt"
    python3 "$here/mp_drive.py" "$2" - modes >"$tmp/mdref.txt" &&
        [ -s "$tmp/md.txt" ] &&
        [ "$(wc -l <"$tmp/md.txt")" -eq "$(wc -l <"$tmp/mdref.txt")" ] &&
        paste "$tmp/md.txt" "$tmp/mdref.txt" | awk '{ d = ($1 - $2) / $2; if (d < 0) d = -d
            if (d > w) w = d } END { printf "# %d modes, worst %.3g\n", NR, w; exit !(w <= 1e-9) }'
    checked "$1"
}

# 10 t on 1 N/m to the frame, 1 g on 1e7 N/m to it, 1 kg on 1e3 N/m to
# that: w^2 spreads over 1e14.
cat >"$tmp/spread3.model" <<'EOM'
units si
mass a 10000
mass b 0.001
mass c 1
link g a ground 1 0.1
link l a b 1e7 1
link l2 b c 1000 1
force a
EOM
modes_against "--modes of a 3-mass model spread over 1e14 in w^2" "$tmp/spread3.model"
# 1e-6 kg on 1e9 N/m beside 1e4 kg on 0.01 N/m (1e21): dsygv's first w^2
# comes out negative, and --modes was refused.
cat >"$tmp/spread4.model" <<'EOM'
units si
mass a 10000
mass b 0.000001
mass c 1
mass d 100
link g a ground 0.01 0.1
link l a b 1e9 1
link l2 b c 1000 1
link l3 c d 10 1
force a
EOM
modes_against "--modes of a 4-mass model spread over 1e21 in w^2" "$tmp/spread4.model"
# A 30-mass branched chain with masses and springs over 7 decades.
python3 "$here/../bench/branched.py" 30 4 |
    awk '$1 == "mass" { $3 = $3 * 10 ^ ((NR % 8) - 4) } $1 == "link" { $5 = $5 * 10 ^ (((NR * 3) % 8) - 4) } { print }' \
        >"$tmp/spread30.model"
modes_against "--modes of a 30-mass branched chain over 7 decades" "$tmp/spread30.model"
