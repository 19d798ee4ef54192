#!/bin/sh
# cli_core.sh: end-to-end tests of the tfgen binary: the Bode report, options,
# formats, and every bad input (one-line message, exit status 2, no output file).
. "$(dirname "$0")/clilib.sh"

# bad NAME MESSAGE MODEL-TEXT [OPTIONS...]: tfgen on the model must exit 2
# with exactly one stderr line containing MESSAGE, and leave no -o file.
bad() {
    name=$1 msg=$2 text=$3
    shift 3
    printf '%b' "$text" >"$tmp/bad.model"
    rm -f "$tmp/out.tsv"
    "$TFGEN" --model "$tmp/bad.model" -o "$tmp/out.tsv" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    lines=$(wc -l <"$tmp/stderr")
    if [ "$status" -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF -- "$msg" "$tmp/stderr" &&
        [ ! -e "$tmp/out.tsv" ] && [ -z "$(ls "$tmp" | grep tmp)" ] && [ ! -s "$tmp/stdout" ]; then
        ok "$name"
    else
        notok "$name (status $status, stderr: $(cat "$tmp/stderr"))"
    fi
}

m2='mass a 1.5\nmass b 2.5\n'

# --- every bad input of a model or an option -------------------------------
bad "unknown directive" "bad.model:3: unknown directive 'spring'" "mass a 1\nforce a\nspring s a ground 1 1\n"
bad "wrong field count" "bad.model:3: expected 'link NAME MASS1 MASS2 K C', got 5 fields" "${m2}link l a b 1\nforce a\n"
bad "number does not parse" "bad.model:1: mass: expected a number, got '1,5'" "mass a 1,5\nforce a\n"
bad "NaN" "bad.model:1: mass: 'nan' is not a finite number" "mass a nan\nforce a\n"
bad "infinite" "bad.model:3: link 'l' k: 'inf' is not a finite number" "${m2}link l a b inf 1\nforce a\n"
bad "overflow" "bad.model:3: link 'l' c: '1e999' is out of the range of a double" "${m2}link l a b 1 1e999\nforce a\n"
bad "mass zero" "bad.model:1: mass 'a' must be > 0 kg, got '0'" "mass a 0\nforce a\n"
bad "mass negative" "bad.model:2: mass 'b' must be > 0 kg, got '-3'" "mass a 1\nmass b -3\nforce a\n"
bad "k negative" "bad.model:3: link 'l': k and c must be >= 0, got -1 and 1" "${m2}link l a b -1 1\nforce a\n"
bad "c negative" "bad.model:3: link 'l': k and c must be >= 0, got 1 and -2" "${m2}link l a b 1 -2\nforce a\n"
bad "k and c zero" "bad.model:3: link 'l': k and c are both 0" "${m2}link l a b 0 0\nforce a\n"
bad "duplicate mass" "bad.model:2: duplicate mass 'a' (first at line 1)" "mass a 1\nmass a 2\nforce a\n"
bad "duplicate link" "bad.model:4: duplicate link 'l' (first at line 3)" "${m2}link l a b 1 1\nlink l a b 2 2\nforce a\n"
bad "unknown mass in link" "bad.model:3: link 'Q': unknown mass 'pelvs' (masses: a, b)" "${m2}link Q a pelvs 1 1\nforce a\n"
bad "link to itself" "bad.model:3: link 'l' joins 'b' to itself" "${m2}link l b b 1 1\nforce a\n"
bad "no input" "bad.model:3: no input directive" "${m2}link l a b 1 1\n"
bad "two forces" "bad.model:4: second input directive 'force' (the first at line 3)" "${m2}force a\nforce b\n"
bad "force unknown mass" "bad.model:3: force: unknown mass 'z' (masses: a, b)" "${m2}force z\n"
bad "output unknown mass" "bad.model:4: output: unknown mass 'z' (masses: a, b; or rel:A:B, link:NAME, reaction)" "${m2}force a\noutput a z\n"
bad "no masses" "bad.model:2: no 'mass' directive" "# nothing\nforce a\n"
bad "empty file" "bad.model:1: empty file" ""
bad "not text" "bad.model:1: not a text file (byte 0x00 at column 5)" "mass\000a 1\n"
bad "binary junk" "bad.model:1: not a text file" "\177ELF\002\001\001\000"
bad "output not joined to the force" \
    "bad.model:5: output 'b' is not joined to the force mass 'a' by any link: its response is identically zero" \
    "${m2}link g a ground 100 1\nforce a\noutput a b\n"
bad "--output not joined to the force" "--output: output 'b' is not joined to the force mass 'a'" \
    "${m2}link g a ground 100 1\nforce a\n" --output b
bad "unknown --output lists the valid names" "--output: unknown mass 'hed' (masses: a, b; or rel:A:B, link:NAME, reaction)" \
    "${m2}link l a b 100 1\nforce a\n" --output a,hed
bad "fmin zero" "frequencies must be finite and > 0" "${m2}link l a b 100 1\nforce a\n" --fmin 0
bad "fmin negative" "frequencies must be finite and > 0" "${m2}link l a b 100 1\nforce a\n" --fmin -1
bad "fmax below fmin" "--fmax 1 Hz is below --fmin 10 Hz" "${m2}link l a b 100 1\nforce a\n" --fmin 10 --fmax 1
bad "frequency at an undamped pole" "is at a pole of the model" \
    "mass a 1\nlink s a ground 39.47841760435743 0\nforce a\n" --fmin 1 --fmax 1 --points 1

# --- command line ------------------------------------------------------------
"$TFGEN" --no-such-option >"$tmp/o" 2>"$tmp/e"
[ $? -eq 2 ] && [ "$(cat "$tmp/e")" = "$(printf "tfgen: unknown option '--no-such-option'\ntry 'tfgen --help'")" ] &&
    ok "unknown option: one line, a pointer to --help, exit 2" ||
    notok "unknown option: one line, a pointer to --help, exit 2 ($(cat "$tmp/e"))"
"$TFGEN" --points abc >/dev/null 2>"$tmp/e"
[ $? -eq 2 ] && grep -q "points: expected a positive integer, got 'abc'" "$tmp/e" &&
    ok "--points abc quoted" || notok "--points abc quoted"
"$TFGEN" --fmin 1x >/dev/null 2>"$tmp/e"
[ $? -eq 2 ] && grep -q "fmin: expected a finite number, got '1x'" "$tmp/e" &&
    ok "--fmin 1x quoted" || notok "--fmin 1x quoted"
"$TFGEN" --format xml >/dev/null 2>"$tmp/e"
[ $? -eq 2 ] && grep -q "format: expected text, tsv, csv or json, got 'xml'" "$tmp/e" &&
    ok "--format xml refused" || notok "--format xml refused"
"$TFGEN" --model /nonexistent.model >/dev/null 2>"$tmp/e"
[ $? -eq 2 ] && grep -q "cannot open '/nonexistent.model': No such file or directory" "$tmp/e" &&
    ok "missing model file" || notok "missing model file"
"$TFGEN" --help >"$tmp/o" 2>&1
status=$?
# The options are the rows of the table in src/cli/options.c.
nopts=$(sed -n "s/^ *{\"\([a-z-]*\)\", [0-9a-zA-Z']*, [a-z_]*_argument.*/\1/p" src/cli/options.c | wc -l)
check "the option table has its 43 rows" [ "$nopts" -eq 43 ]
missing=""
for opt in $(sed -n "s/^ *{\"\([a-z-]*\)\", [0-9a-zA-Z']*, [a-z_]*_argument.*/\1/p" src/cli/options.c 2>/dev/null); do
    grep -q -- "--$opt" "$tmp/o" || missing="$missing --$opt"
done
[ $status -eq 0 ] && [ -z "$missing" ] && grep -q '^usage: tfgen' "$tmp/o" &&
    ok "--help lists every option" || notok "--help lists every option (missing:$missing)"
"$TFGEN" --version | grep -Eq '^tfgen [0-9]+\.[0-9]+' && ok "--version" || notok "--version"
missing=""
for opt in $(sed -n "s/^ *{\"\([a-z-]*\)\", [0-9a-zA-Z']*, [a-z_]*_argument.*/\1/p" src/cli/options.c 2>/dev/null); do
    esc=$(printf '%s' "$opt" | sed 's/-/\\-/g')
    grep -qF -- "\\-\\-$esc" doc/tfgen.1 || missing="$missing --$opt"
done
[ -z "$missing" ] && ok "the man page names every option" || notok "the man page misses:$missing"

# --- the Bode report -----------------------------------------------------------
"$TFGEN" --output head --bode >"$tmp/head.txt" 2>"$tmp/e"
[ $? -eq 0 ] && [ ! -s "$tmp/e" ]
checked "main job exits 0 and is quiet"
rows=$(grep -vc '^#' "$tmp/head.txt")
check "main job prints 500 rows" [ "$rows" -eq 500 ]
check "text header names the columns" grep -Eq '^# +freq_hz +head_mag_db +head_phase_deg$' "$tmp/head.txt"
"$TFGEN" --format tsv --points 301 >"$tmp/all.tsv"
check "tsv header" [ "$(head -n 1 "$tmp/all.tsv")" = "$(printf 'freq_hz\tseat_mag_db\tseat_phase_deg\thead_mag_db\thead_phase_deg\tlumbar_mag_db\tlumbar_phase_deg')" ]
check "tsv has 301 rows" [ "$(wc -l <"$tmp/all.tsv")" -eq 302 ]
check "tsv ends exact" grep -q '^100	' "$tmp/all.tsv"
check "tsv starts exact" grep -q '^0.10000000000000001	' "$tmp/all.tsv"
check "tsv 17 digits" grep -Eq '	-[0-9]\.[0-9]{15,16}|	-[0-9]{2}\.[0-9]{14,15}' "$tmp/all.tsv"
# Phase: anchored at -180 for the floating body, no jumps of 180 or more.
awk -F'\t' 'NR == 2 { if ($3 > -179 || $3 < -181) bad = 1 }
    NR > 2 { for (c = 3; c <= 7; c += 2) { d = $c - prev[c]; if (d < 0) d = -d; if (d >= 180) bad = 1 } }
    NR > 1 { for (c = 3; c <= 7; c += 2) prev[c] = $c }
    END { exit bad }' "$tmp/all.tsv"
check "phase anchored at -180 and continuous" [ $? -eq 0 ]
# A long table into a file is written while it is computed, into a pipe only
# after every row is: the same bytes either way; a failed run leaves a file
# that stdout appends to as it was.
"$TFGEN" --format tsv --points 60001 -o "$tmp/long.tsv"
"$TFGEN" --format tsv --points 60001 | cat >"$tmp/long-pipe.tsv"
"$TFGEN" --format tsv --points 60001 >"$tmp/long-redirect.tsv"
check "a streamed long table equals the one written after computing" \
    cmp -s "$tmp/long.tsv" "$tmp/long-pipe.tsv"
check "standard output to a file streams the same table" cmp -s "$tmp/long.tsv" "$tmp/long-redirect.tsv"
check "the long table has every row" [ "$(wc -l <"$tmp/long.tsv")" -eq 60002 ]
printf 'kept\n' >"$tmp/append.txt"
"$TFGEN" --format tsv --points 60001 --output nosuch >>"$tmp/append.txt" 2>/dev/null
[ $? -eq 2 ] && [ "$(cat "$tmp/append.txt")" = kept ]
checked "a failed run leaves the file stdout appends to as it was"
"$TFGEN" --format tsv --points 3 >>"$tmp/append.txt"
[ "$(wc -l <"$tmp/append.txt")" -eq 5 ] && [ "$(head -n 1 "$tmp/append.txt")" = kept ]
checked "a run appending to a file adds its table after the old text"
"$TFGEN" --format csv --points 3 --rad --output lumbar >"$tmp/x.csv"
check "csv with --rad" [ "$(head -n 1 "$tmp/x.csv")" = "freq_rad_s,lumbar_mag_db,lumbar_phase_deg" ]
check "csv rad column" grep -q '^628.31853071795' "$tmp/x.csv"
"$TFGEN" --format json --points 2 --output seat >"$tmp/x.json"
check "json shape" grep -q '"columns": \["freq_hz", "seat_mag_db", "seat_phase_deg"\], "rows": \[' "$tmp/x.json"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["rows"]) == 2' "$tmp/x.json"
    check "json parses" [ $? -eq 0 ]
fi
"$TFGEN" --points 7 --quantity acc --format tsv --output seat >"$tmp/acc.tsv"
"$TFGEN" --points 7 --format tsv --output seat >"$tmp/disp.tsv"
# acc = -w^2 disp: +40 log10(w) dB.
paste "$tmp/acc.tsv" "$tmp/disp.tsv" | awk -F'\t' 'NR > 1 { w = 2 * 3.141592653589793 * $1;
    d = $2 - $5 - 40 * log(w) / log(10); if (d < 0) d = -d; if (d > 1e-9) bad = 1 } END { exit bad }'
check "--quantity acc is -w^2 times disp" [ $? -eq 0 ]
"$TFGEN" --points 5 -o "$tmp/o.txt" >"$tmp/stdout"
[ -s "$tmp/o.txt" ] && [ ! -s "$tmp/stdout" ]
checked "-o writes the file, not stdout"
check "-o leaves no temporary" [ -z "$(ls "$tmp" | grep tmp)" ]
(cd "$tmp" && "$TFGEN" --points 5 -o - >"$tmp/dash.txt" && "$TFGEN" --points 5 >"$tmp/plain.txt")
cmp -s "$tmp/dash.txt" "$tmp/plain.txt" && [ -s "$tmp/dash.txt" ] && [ ! -e "$tmp/-" ]
checked "-o - writes standard output, as without -o, and no file named -"
"$TFGEN" --model data/seated12.model --points 5 --format tsv >"$tmp/file.tsv"
"$TFGEN" --points 5 --format tsv >"$tmp/builtin.tsv"
check "built-in model equals data/seated12.model" cmp -s "$tmp/file.tsv" "$tmp/builtin.tsv"
"$TFGEN" --points 5 --format tsv --set mass.seat=12 >"$tmp/set.tsv"
"$TFGEN" --points 5 --format tsv --model data/seated12-table1.model >"$tmp/t1.tsv"
check "--set mass.seat=12 equals the Table 1 model" cmp -s "$tmp/set.tsv" "$tmp/t1.tsv"
exit 0
