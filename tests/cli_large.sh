#!/bin/sh
# cli_large.sh: models at and beyond the reader's limits (10^6 masses, 10^7
# links, 1 GiB), generated on the fly, and the dense state space's limit of
# 1000 masses.  The link limit needs a 290 MB input and 1.2 GB of memory,
# so it runs only with TFGEN_LARGE=1 (about 20 s).
. tests/clilib.sh

# refused NAME MESSAGE [tfgen arguments...] < input: exit 2, one line on
# stderr that is exactly "tfgen: MESSAGE", nothing on stdout.
refused() {
    name=$1 msg=$2
    shift 2
    "$TFGEN" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    if [ "$status" -eq 2 ] && [ "$(cat "$tmp/stderr")" = "tfgen: $msg" ] && [ ! -s "$tmp/stdout" ]; then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(head -c 300 "$tmp/stderr"))"
    fi
}

# stream CMD...: runs the generator CMD into the FIFO $tmp/in in the
# background, for a test that reads <"$tmp/in" in this shell (a pipe into
# refused would run it in a subshell, and its count would be lost).
mkfifo "$tmp/in"
stream() { "$@" >"$tmp/in" 2>/dev/null & }

dense="the dense state space (poles, zeros, modes, time responses, the Hessenberg response) is limited to 1000 masses"

# A random branched chain of 20,000 masses: each mass hangs on an earlier one.
awk 'BEGIN { n = 20000; srand(7);
             for (i = 0; i < n; i++) printf "mass m%d %.6g\n", i, 0.5 + rand();
             print "link g m0 ground 1000 2";
             for (i = 1; i < n; i++) printf "link l%d m%d m%d %.6g 1.5\n", i, int(i * rand()), i, 500 + 1000 * rand();
             print "force m0"; print "output m19999 m7" }' >"$tmp/chain.model"
# The count in the message is the parsed model's: the file was read whole.
refused "a 20,000-mass chain parses; --poles names the dense limit" \
    "model '$tmp/chain.model' has 20000 masses; $dense" --model "$tmp/chain.model" --poles
refused "--peaks on it too (only --bode has a sparse path)" \
    "model 'stdin' has 20000 masses; $dense" --model - --peaks <"$tmp/chain.model"
# On a moving frame the frame is one more mass of the dense state space: a
# 1000-mass body is refused with its own count and why.
awk 'BEGIN { for (i = 0; i < 1000; i++) printf "mass m%d 1.5\n", i;
             print "link g m0 ground 1000 2";
             for (i = 1; i < 1000; i++) printf "link l%d m%d m%d 800 1.5\n", i, i - 1, i;
             print "motion ground"; print "output m999" }' >"$tmp/frame.model"
refused "a 1000-mass body on a moving frame: --poles names the frame's extra mass" \
    "model '$tmp/frame.model' has 1000 masses on a moving frame, which its dense state space counts as one more; $dense" \
    --model "$tmp/frame.model" --poles
"$TFGEN" --model "$tmp/frame.model" --bode --points 3 --format tsv >"$tmp/stdout" 2>"$tmp/stderr"
[ $? -eq 0 ] && [ "$(wc -l <"$tmp/stdout")" -eq 4 ]
checked "its --bode is answered (the sparse solve has no dense limit)"
cp "$tmp/chain.model" "$tmp/dup.model"
echo "link l17 m3 m4 1 1" >>"$tmp/dup.model"
refused "a duplicate link at the end of it names both lines" \
    "$tmp/dup.model:40003: duplicate link 'l17' (first at line 20018)" --model "$tmp/dup.model"

# One mass past the limit, streamed: no file is written.
stream awk 'BEGIN { for (i = 0; i <= 1000000; i++) printf "mass m%d 1.5\n", i; print "force m0" }'
refused "1,000,001 masses on stdin: the limit of 10^6" "stdin:1000001: more than 1000000 masses" \
    --model - <"$tmp/in"

# 1 GiB + 1: a regular file is refused before it is read (a sparse file
# takes no disk), a pipe when it grows past the limit.
: >"$tmp/big.model"
truncate -s 1073741825 "$tmp/big.model"
refused "a file of 1 GiB + 1 byte" "$tmp/big.model:1: file is larger than the limit of 1073741824 bytes" \
    --model "$tmp/big.model"
truncate -s 1073741824 "$tmp/big.model"
refused "a file of exactly 1 GiB is read (and its NUL bytes refused)" \
    "$tmp/big.model:1: line longer than 4096 bytes" --model "$tmp/big.model"
line=$(awk 'BEGIN { printf "#"; for (i = 0; i < 4000; i++) printf "x" }')
endless() {
    printf 'mass a 1\nforce a\n'
    yes "$line"
}
stream endless
refused "an endless input on stdin: refused past 1 GiB" \
    "stdin:1: file is larger than the limit of 1073741824 bytes" --model - <"$tmp/in"

if [ "${TFGEN_LARGE:-0}" = 1 ]; then
    stream awk 'BEGIN { for (i = 0; i < 1000; i++) printf "mass m%d 1.5\n", i;
                        for (l = 0; l <= 10000000; l++)
                            printf "link l%d m%d m%d 10 1\n", l, l % 1000, (l + 1 + int(l / 1000) % 999) % 1000;
                        print "force m0" }'
    refused "10,000,001 links on stdin: the limit of 10^7" "stdin:10001001: more than 10000000 links" \
        --model - <"$tmp/in"
else
    echo "# skipped: the 10^7-link limit (TFGEN_LARGE=1 runs it; tests/test_linklimit.c checks its message at 3 links)"
fi
wait
echo "# $n tests"
