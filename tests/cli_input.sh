#!/bin/sh
# cli_input.sh: end-to-end tests of model input as editors write it: a
# byte-order mark, CRLF line ends, invisible spaces and non-ASCII names
# named with line and column, and --model - reading standard input.
. "$(dirname "$0")/clilib.sh"

# refused NAME MESSAGE MODEL-TEXT: tfgen on the model (printf %b text) exits
# 2 with exactly the one stderr line "tfgen: MESSAGE", and prints nothing.
refused() {
    name=$1 msg=$2
    printf '%b' "$3" >"$tmp/in.model"
    (cd "$tmp" && "$TFGEN" --model in.model --zpk >"$tmp/stdout" 2>"$tmp/stderr")
    status=$?
    if [ "$status" -eq 2 ] && [ "$(cat "$tmp/stderr")" = "tfgen: $msg" ] && [ ! -s "$tmp/stdout" ]
    then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(cat "$tmp/stderr"))"
    fi
}

plain='mass seat 15.3\nmass head 5.1\nlink L seat head 3150 71.5\nlink cushion seat ground 3000 60\nforce seat\noutput head\n'
printf '%b' "$plain" >"$tmp/plain.model"
"$TFGEN" --model "$tmp/plain.model" --zpk --format tsv >"$tmp/plain.tsv"

# --- --model - -------------------------------------------------------------
"$TFGEN" --model - --zpk --format tsv <"$tmp/plain.model" >"$tmp/stdin.tsv"
check "--model - reads the model from standard input" cmp -s "$tmp/plain.tsv" "$tmp/stdin.tsv"
"$TFGEN" --model - --poles <"$tmp/plain.model" >"$tmp/stdin.txt"
check "--model -: the report names the model stdin" grep -q '^# model stdin: 4 poles' "$tmp/stdin.txt"
printf 'mass a 1\nforce b\n' | "$TFGEN" --model - >"$tmp/stdout" 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 2 ] && [ "$(cat "$tmp/stderr")" = "tfgen: stdin:2: force: unknown mass 'b' (masses: a)" ]; then
    ok "--model -: a message names stdin and its line"
else
    notok "--model -: a message names stdin and its line"
fi

# --- the same model as editors save it ------------------------------------
printf '\357\273\277%b' "$plain" >"$tmp/bom.model"
"$TFGEN" --model "$tmp/bom.model" --zpk --format tsv >"$tmp/bom.tsv"
check "a UTF-8 byte-order mark at the start is skipped" cmp -s "$tmp/plain.tsv" "$tmp/bom.tsv"
printf '%b' "$plain" | sed 's/$/\r/' >"$tmp/crlf.model"
"$TFGEN" --model "$tmp/crlf.model" --zpk --format tsv >"$tmp/crlf.tsv"
check "CRLF line ends read as LF" cmp -s "$tmp/plain.tsv" "$tmp/crlf.tsv"
printf '# Sitzfl\303\244che, \302\240 in a comment\n%b' "$plain" >"$tmp/utf8.model"
"$TFGEN" --model "$tmp/utf8.model" --zpk --format tsv >"$tmp/utf8.tsv"
check "UTF-8 in a comment is fine" cmp -s "$tmp/plain.tsv" "$tmp/utf8.tsv"

# --- what looks like a space but is not -----------------------------------
refused "no-break space, with line and column" \
    "in.model:3:9: no-break space (U+00A0): use a plain space" \
    'mass a 1\nmass b 2\nlink L a\302\240b 10 1\nforce a\n'
refused "zero-width space" "in.model:2:7: zero-width space (U+200B): delete it" \
    'mass a 1\nforce \342\200\213a\n'
refused "a lone CR inside a line" \
    "in.model:1:9: carriage return (CR) inside a line: use LF or CRLF line ends" \
    'mass a 1\rforce a\n'
refused "a non-ASCII mass name says names are ASCII" \
    "in.model:1:13: mass name 'pelvis_$(printf '\303\244')' has a character that is not ASCII: names are ASCII letters (A-Z, a-z), digits (0-9), '_' and '-', at most 63 of them" \
    'mass pelvis_\303\244 27.2\nforce a\n'

# --- --set names the valid links ------------------------------------------
"$TFGEN" --model "$tmp/plain.model" --set link.Q.k=1 >"$tmp/stdout" 2>"$tmp/stderr"
status=$?
[ "$status" -eq 2 ] && grep -qF "unknown link 'Q' (links: L, cushion)" "$tmp/stderr"
checked "an unknown --set link lists the links"

echo "# $n tests"
