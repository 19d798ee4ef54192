#!/bin/sh
# cli_latex.sh: --equations=latex is a document pdflatex compiles, for the
# paper's model and for a user model with long names, '_' and '-' in them
# and more masses than the paper's; nothing runs off the page.  Skipped,
# with a message, where pdflatex is not installed (Debian: texlive-latex-base).
. "$(dirname "$0")/clilib.sh"

# compiles NAME [OPTIONS...]: tfgen --equations=latex OPTIONS into a fresh
# directory, then pdflatex; passes when the PDF is written and the log has
# no overfull box.
compiles() {
    name=$1
    shift
    if ! command -v pdflatex >/dev/null 2>&1; then
        n=$((n + 1))
        echo "ok $n - $name # skip pdflatex not found"
        return
    fi
    d=$(mktemp -d "$tmp/tex.XXXXXX")
    if "$TFGEN" --equations=latex "$@" >"$d/eq.tex" &&
        (cd "$d" && pdflatex -halt-on-error -interaction=nonstopmode eq.tex </dev/null >pdflatex.out 2>&1) &&
        [ -s "$d/eq.pdf" ] && ! grep -q '^Overfull' "$d/eq.log"; then
        ok "$name"
    else
        notok "$name ($(grep -m 1 -e '^!' -e '^Overfull' "$d/eq.log" 2>/dev/null))"
    fi
}

compiles "--equations=latex compiles: the paper's model"

# Fifteen masses in a chain with a link to ground; names with '_' and '-'.
{
    i=0
    while [ $i -lt 15 ]; do
        echo "mass seg_$i-upper 1.$i"
        i=$((i + 1))
    done
    i=1
    while [ $i -lt 15 ]; do
        echo "link spine_$i-disc seg_$((i - 1))-upper seg_$i-upper 10$i 3.5"
        i=$((i + 1))
    done
    echo "link base_pad seg_0-upper ground 500 0"
    echo "force seg_0-upper"
} >"$tmp/chain.model"
compiles "--equations=latex compiles: 15 masses, long names with _ and -" --model "$tmp/chain.model"
"$TFGEN" --equations=latex --model "$tmp/chain.model" >"$tmp/chain.tex"
check "--equations=latex: a '-' in a name is a hyphen, not a minus" \
    grep -qF 'B_{\mathrm{spine\_1\text{-}disc}}' "$tmp/chain.tex"

echo "# $n tests"
