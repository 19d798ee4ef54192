#!/bin/sh
# cli_readme.sh: every command README.md and doc/tour.md (the rest of its
# tour) show is run, and where they show the output, the output is
# compared.  The pages' conventions:
#
# - A fenced block opened with ```console holds commands and their output.
#   A line "$ COMMAND" is a command: it runs in sh, in a scratch directory
#   holding links to the repository's data/ and examples/, with
#   `tfgen` on PATH standing for the binary under test, and must exit 0.
#   The lines after it, up to the next "$ " line or the end of the block,
#   are what it prints (standard output and standard error together).
#   A line that is exactly "..." stands for one or more lines left out;
#   trailing white space is ignored.  Where the text differs only in numbers
#   that agree to 1e-9 relative (the last digits depend on the machine's
#   libm and BLAS), the test passes and says so.
# - A fenced block opened with ```sh holds the set-up commands (in the
#   README only): each of its lines that is not a comment must be a line of
#   .ci/run, which runs them; a part "./tfgen ARGS" of such a line is also
#   run here (exit 0).
# - No line starting with "$ " may stand outside a ```console block.
# - An inline code span of the prose that is a tfgen command (`tfgen --...`)
#   runs too, with its output discarded, and must exit 0.
#
# On a mismatch the test prints a unified diff of the page's block against
# what the command printed: update the page from the "+" lines.
. "$(dirname "$0")/clilib.sh"
readme=${README:-README.md}
pages="$readme doc/tour.md"
top=$PWD

mkdir -p "$tmp/bin" "$tmp/work"
ln -s "$TFGEN" "$tmp/bin/tfgen"
for d in data examples; do
    ln -s "$top/$d" "$tmp/work/$d"
done

# match TOL WANT GOT: exit 0 when GOT is WANT with each "..." line standing
# for one or more lines (dynamic programming over both, so no greedy
# mistakes).  With TOL > 0 two lines also match when they have the same
# words and their numbers agree to TOL relative: the last printed digits of
# a value depend on the libm and BLAS code paths (other CPUs, or valgrind's
# emulated one), not on tfgen.
match() {
    awk -v tol="$1" '
        function num(w) {
            return w ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/
        }
        function same(x, y,    nx, ny, wx, wy, k, d, m) {
            if (x == y) return 1
            if (tol == 0) return 0
            nx = split(x, wx); ny = split(y, wy)
            if (nx != ny) return 0
            for (k = 1; k <= nx; k++) {
                if (wx[k] == wy[k]) continue
                if (!num(wx[k]) || !num(wy[k])) return 0
                d = wx[k] - wy[k]; if (d < 0) d = -d
                m = wx[k] < 0 ? -wx[k] : wx[k]
                if (d > tol * m) return 0
            }
            return 1
        }
        FNR == 1 { f++ }
        { sub(/[ \t]+$/, "") }
        f == 1 { e[ne++] = $0; next }
        { a[na++] = $0 }
        END {
            for (i = ne; i >= 0; i--)
                for (j = na; j >= 0; j--) {
                    if (i == ne) { d[i, j] = (j == na); continue }
                    if (j == na) { d[i, j] = 0; continue }
                    if (e[i] == "...") d[i, j] = d[i + 1, j + 1] || d[i, j + 1]
                    else d[i, j] = d[i + 1, j + 1] && same(e[i], a[j])
                }
            exit !d[0, 0]
        }' "$2" "$3"
}

# split_page PAGE: splits the page into cmd/N.sh (a command), cmd/N.want (its
# output as shown) and cmd/N.line (its line in the page); setup.txt gets
# the lines of the ```sh blocks, stray.txt the "$ " lines outside console
# blocks and inline.txt the tfgen commands of the prose.
split_page() {
    rm -rf "$tmp/cmd"
    mkdir "$tmp/cmd"
    awk -v dir="$tmp/cmd" -v setup="$tmp/setup.txt" -v stray="$tmp/stray.txt" \
        -v inline="$tmp/inline.txt" '
        /^```/ {
            if (lang == "") { lang = substr($0, 4); if (lang == "") lang = "-"; next }
            lang = ""; next
        }
        lang == "console" && /^\$ / {
            n++
            printf "%s\n", substr($0, 3) >(dir "/" n ".sh")
            printf "%d\n", NR >(dir "/" n ".line")
            printf "" >(dir "/" n ".want")
            next
        }
        lang == "console" && n > 0 { print >(dir "/" n ".want"); next }
        lang == "sh" && !/^[ \t]*(#|$)/ { print >setup; next }
        lang != "console" && /^\$ / { printf "%d: %s\n", NR, $0 >stray }
        lang == "" {
            line = $0
            while (match(line, /`tfgen --[^`]*`/)) {
                printf "%d\t%s\n", NR, substr(line, RSTART + 1, RLENGTH - 2) >inline
                line = substr(line, RSTART + RLENGTH)
            }
        }
        END { printf "" >setup; printf "" >stray; printf "" >inline }
    ' "$1"
}

# check_page PAGE: runs and compares the page's commands.
check_page() {
    page=$1
    split_page "$page"
    ncmd=$(ls "$tmp/cmd" | grep -c '\.sh$')
    check "$page shows commands in console blocks ($ncmd)" [ "$ncmd" -gt 0 ]
    check "$page: no \"\$ \" command outside a console block" [ ! -s "$tmp/stray.txt" ]
    [ -s "$tmp/stray.txt" ] && sed 's/^/#   /' "$tmp/stray.txt"

    i=1
    while [ "$i" -le "$ncmd" ]; do
        c=$tmp/cmd/$i
        line=$(cat "$c.line")
        text=$(cat "$c.sh")
        (cd "$tmp/work" && PATH=$tmp/bin:$PATH sh "$c.sh") >"$c.got" 2>&1
        status=$?
        if [ "$status" -ne 0 ]; then
            notok "$page:$line: \$ $text (exit status $status)"
            sed 's/^/#   /' "$c.got" | head -n 5
        elif [ ! -s "$c.want" ]; then
            ok "$page:$line: \$ $text (runs)"
        elif match 0 "$c.want" "$c.got"; then
            ok "$page:$line: \$ $text (output as shown)"
        elif match 1e-9 "$c.want" "$c.got"; then
            ok "$page:$line: \$ $text (output as shown, numbers to 1e-9)"
        else
            notok "$page:$line: \$ $text (output differs: page -, program +)"
            diff -u "$c.want" "$c.got" | sed 1,2d
        fi
        i=$((i + 1))
    done

    # The prose's inline commands.
    while IFS="$(printf '\t')" read -r line text; do
        if (cd "$tmp/work" && PATH=$tmp/bin:$PATH sh -c "$text") >/dev/null 2>"$tmp/inline.err"; then
            ok "$page:$line: \`$text\` runs"
        else
            notok "$page:$line: \`$text\` fails: $(head -n 1 "$tmp/inline.err")"
        fi
    done <"$tmp/inline.txt"
}

for p in $pages; do
    check_page "$p"
done

# The set-up commands are .ci/run's, and their ./tfgen runs.
split_page "$readme"
while IFS= read -r l; do
    if grep -qxF -- "$l" .ci/run; then
        ok "README.md set-up command is in .ci/run: $l"
    else
        notok "README.md set-up command is not a line of .ci/run: $l"
    fi
    args=$(printf '%s\n' "$l" | sed -n 's/.*\.\/tfgen \([^&|;]*\).*/\1/p')
    if [ -n "$args" ]; then
        # shellcheck disable=SC2086 # the README's arguments, split as sh would
        check "README.md set-up: tfgen $args" sh -c "'$TFGEN' $args >/dev/null"
    fi
done <"$tmp/setup.txt"
check "README.md has set-up commands" [ -s "$tmp/setup.txt" ]
