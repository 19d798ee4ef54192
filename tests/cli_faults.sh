#!/bin/sh
# cli_faults.sh: limits, write errors, closed pipes, frequencies at a pole,
# overflowing models, atomic -o files, and the fuzzers' regression inputs,
# all through the built binary.
. "$(dirname "$0")/clilib.sh"
top=$PWD

# refused NAME MESSAGE ARGS...: tfgen must exit 2 with one stderr line
# holding MESSAGE, print nothing, and leave no -o file nor temporary.
refused() {
    name=$1 msg=$2
    shift 2
    rm -f "$tmp/out.tsv"
    "$TFGEN" -o "$tmp/out.tsv" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    if [ "$status" -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] &&
        grep -qF -- "$msg" "$tmp/stderr" && [ ! -e "$tmp/out.tsv" ] && [ ! -s "$tmp/stdout" ] &&
        [ -z "$(ls "$tmp" | grep '\.tmp')" ]; then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(head -c 300 "$tmp/stderr"))"
    fi
}

# --- documented limits (model.h, freqresp.h) ---------------------------------
# The model-file limits (10^6 masses, 10^7 links, 1 GiB) are in cli_large.sh.
awk 'BEGIN { for (i = 0; i <= 1000; i++) printf "mass m%d 1.5\n", i;
             print "link g m0 ground 100 1";
             for (i = 1; i <= 1000; i++) printf "link l%d m%d m%d 10 1\n", i, i - 1, i;
             print "force m0" }' >"$tmp/masses.model"
refused "1001 masses: the dense limit of 1000 (--poles)" \
    "masses.model' has 1001 masses; the dense state space (poles, zeros, modes, time responses, the Hessenberg response) is limited to 1000 masses" \
    --model "$tmp/masses.model" --poles
awk 'BEGIN { printf "mass a 1 #"; for (i = 0; i < 4100; i++) printf "x"; print ""; print "force a" }' \
    >"$tmp/line.model"
refused "a line above 4096 bytes" "line.model:1: line longer than 4096 bytes" --model "$tmp/line.model"
refused "--points above 10^8" "--points must be 1 to 100000000, got 100000001" --points 100000001
refused "--points 0" "--points must be 1 to 100000000, got 0" --points 0

# --- models whose numbers overflow -------------------------------------------
printf 'mass a 1e-300\nmass b 2\nlink s a b 1e300 5\nforce b\noutput a b\n' >"$tmp/over.model"
refused "k/m overflowing a double is refused, not met by LAPACK" \
    "over.model:1: mass 'a': its links' k/m or c/m overflows a double" --model "$tmp/over.model"

# --- a grid point exactly at an undamped pole, inside a sweep ------------------
# One mass of 1 kg on k = 4 pi^2 N/m: f_n = 1 Hz, the middle of 0.5, 1, 2 Hz.
printf 'mass m 1\nlink s m ground 39.478417604357432 0\nforce m\n' >"$tmp/undamped.model"
for fmt in text tsv json; do
    refused "undamped pole on the grid ($fmt): reported, never printed as inf or nan" \
        "is at a pole of the model" --model "$tmp/undamped.model" --fmin 0.5 --fmax 2 --points 3 \
        --format "$fmt"
done
"$TFGEN" --model "$tmp/undamped.model" --fmin 0.5 --fmax 2 --points 4 --format tsv \
    >"$tmp/near.tsv" 2>"$tmp/stderr"
if [ $? -eq 0 ] && [ "$(wc -l <"$tmp/near.tsv")" -eq 5 ] && ! grep -qi 'nan\|inf' "$tmp/near.tsv"; then
    ok "undamped model off its pole: finite numbers"
else
    notok "undamped model off its pole ($(cat "$tmp/stderr"))"
fi

# --- write errors ---------------------------------------------------------------
if [ -w /dev/full ]; then
    for pts in 5 5000 200000; do
        "$TFGEN" --points $pts --format tsv >/dev/full 2>"$tmp/stderr"
        status=$?
        if [ "$status" -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] &&
            grep -q 'cannot write standard output: No space left on device' "$tmp/stderr"; then
            ok "--points $pts > /dev/full: exit 2 and why"
        else
            notok "--points $pts > /dev/full (status $status, stderr: $(cat "$tmp/stderr"))"
        fi
    done
else
    ok "# SKIP /dev/full not writable here"
fi

# --- a reader that goes away: quiet, with SIGPIPE (default) or EPIPE (ignored) ---
( "$TFGEN" --points 5000 --format tsv 2>"$tmp/pipe.err"; echo $? >"$tmp/pipe.rc" ) | head -n 1 >"$tmp/head"
if [ ! -s "$tmp/pipe.err" ] && [ "$(cat "$tmp/head")" = "$(printf 'freq_hz\tseat_mag_db\tseat_phase_deg\thead_mag_db\thead_phase_deg\tlumbar_mag_db\tlumbar_phase_deg')" ]; then
    ok "tfgen | head ends quietly (status $(cat "$tmp/pipe.rc"))"
else
    notok "tfgen | head: $(cat "$tmp/pipe.err")"
fi
( trap '' PIPE; "$TFGEN" --points 5000 --format tsv 2>"$tmp/pipe.err"; echo $? >"$tmp/pipe.rc" ) | head -n 1 >/dev/null
if [ ! -s "$tmp/pipe.err" ] && [ "$(cat "$tmp/pipe.rc")" -ne 0 ]; then
    ok "tfgen | head with SIGPIPE ignored: EPIPE, quiet, exit $(cat "$tmp/pipe.rc")"
else
    notok "tfgen | head with SIGPIPE ignored (status $(cat "$tmp/pipe.rc")): $(cat "$tmp/pipe.err")"
fi
# 200000 rows go through the pipelined writer (report.c), whose threads must
# stop when the reader does.
( trap '' PIPE; "$TFGEN" --points 200000 --format tsv 2>"$tmp/pipe.err"; echo $? >"$tmp/pipe.rc" ) | head -n 3 >/dev/null
if [ ! -s "$tmp/pipe.err" ] && [ "$(cat "$tmp/pipe.rc")" -ne 0 ]; then
    ok "200000 rows | head with SIGPIPE ignored: quiet, exit $(cat "$tmp/pipe.rc")"
else
    notok "200000 rows | head with SIGPIPE ignored (status $(cat "$tmp/pipe.rc")): $(cat "$tmp/pipe.err")"
fi

# --- atomic -o --------------------------------------------------------------------
echo "old content" >"$tmp/keep.tsv"
"$TFGEN" --model "$tmp/undamped.model" --fmin 0.5 --fmax 2 --points 3 -o "$tmp/keep.tsv" 2>/dev/null
if [ $? -eq 2 ] && [ "$(cat "$tmp/keep.tsv")" = "old content" ] && [ -z "$(ls "$tmp" | grep '\.tmp')" ]; then
    ok "a failed run leaves an existing -o file as it was, and no temporary"
else
    notok "a failed run changed the -o file or left a temporary"
fi
"$TFGEN" --points 9 --format tsv -o "$tmp/keep.tsv" 2>/dev/null
if [ $? -eq 0 ] && [ "$(wc -l <"$tmp/keep.tsv")" -eq 10 ] && [ -z "$(ls "$tmp" | grep '\.tmp')" ]; then
    ok "a successful run replaces it whole"
else
    notok "a successful run did not replace the -o file"
fi
"$TFGEN" -o "$tmp/no/such/dir.tsv" >"$tmp/stdout" 2>"$tmp/stderr"
[ $? -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] &&
    grep -qF "cannot create '$tmp/no/such/dir.tsv'" "$tmp/stderr" && [ ! -e "$tmp/no" ] &&
    ok "-o into a missing directory" || notok "-o into a missing directory ($(cat "$tmp/stderr"))"
# A FIFO (like /dev/null or /dev/stdout, which a test must not touch) is
# written in place: renaming a temporary over it would replace the node.
if mkfifo "$tmp/fifo" 2>/dev/null; then
    cat "$tmp/fifo" >"$tmp/fifo.got" &
    reader=$!
    "$TFGEN" --points 4 --format tsv -o "$tmp/fifo" 2>"$tmp/stderr"
    status=$?
    # Had tfgen renamed a file over the FIFO, the reader would wait forever.
    if [ -p "$tmp/fifo" ]; then wait "$reader"; else kill "$reader" 2>/dev/null; fi
    if [ "$status" -eq 0 ] && [ -p "$tmp/fifo" ] && [ "$(wc -l <"$tmp/fifo.got")" -eq 5 ] &&
        [ -z "$(ls "$tmp" | grep '^fifo\.tmp')" ]; then
        ok "-o onto a FIFO writes through it and leaves it a FIFO"
    else
        notok "-o onto a FIFO (status $status, $(cat "$tmp/stderr"))"
    fi
fi

# --- the fuzzers' inputs: regressions and seeds, through the real binary ----------
# A model input must give exit 0 or 2 (never a signal, never 1), and no nan or
# inf in what is printed.
for f in "$top"/tests/fuzz-regress/model/* "$top"/fuzz/corpus/model/*; do
    [ -f "$f" ] || continue
    "$TFGEN" --model "$f" --points 40 --fmin 0.01 --fmax 1000 >"$tmp/fz.out" 2>"$tmp/fz.err"
    status=$?
    if { [ "$status" -eq 0 ] || [ "$status" -eq 2 ]; } && ! grep -qi '\bnan\b\|\binf\b' "$tmp/fz.out"; then
        ok "fuzz model input $(basename "$f"): exit $status"
    else
        notok "fuzz model input $(basename "$f"): exit $status, $(head -c 200 "$tmp/fz.err")"
    fi
done
# An options input is one argument a line (fuzz/fuzz_options.c); run in an
# empty directory, it must end with exit 0, 1 or 2.
mkdir "$tmp/run"
for f in "$top"/tests/fuzz-regress/options/* "$top"/fuzz/corpus/options/*; do
    [ -f "$f" ] || continue
    status=$(
        cd "$tmp/run" || exit 99
        set --
        while IFS= read -r arg || [ -n "$arg" ]; do set -- "$@" "$arg"; done <"$f"
        "$TFGEN" "$@" >/dev/null 2>&1
        echo $?
    )
    rm -rf "$tmp/run"/* 2>/dev/null
    if [ "$status" -le 2 ]; then
        ok "fuzz options input $(basename "$f"): exit $status"
    else
        notok "fuzz options input $(basename "$f"): exit $status"
    fi
done
