#!/bin/sh
# cli_install.sh: make install into a staging directory (DESTDIR), then an
# outside C file, examples/bode_head.c, built against the installed tree with
# the flags of pkg-config alone: once with the shared library, once static.
# Environment from make test: MAKE, and TFGEN_MAKEVARS (BUILD, SANITIZE) and
# TFGEN_CFLAGS (the sanitizer flags) so that the installed tree is the one
# under test.
. "$(dirname "$0")/clilib.sh"
root=$tmp/root
lib=$root/usr/lib
cc=${CC:-cc}
# A sanitized library needs its runtime in the program that links it.
cflags=${TFGEN_CFLAGS:-}

# shellcheck disable=SC2086 # TFGEN_MAKEVARS is a list of words
if ${MAKE:-make} --no-print-directory install DESTDIR="$root" PREFIX=/usr \
    ${TFGEN_MAKEVARS:-} >"$tmp/install.log" 2>&1; then
    ok "make install DESTDIR=... PREFIX=/usr"
else
    notok "make install DESTDIR=... PREFIX=/usr: $(tail -n 1 "$tmp/install.log")"
fi

missing=
for f in bin/tfgen lib/libtfgen.a lib/libtfgen.so lib/libtfgen.so.0 lib/pkgconfig/tfgen.pc \
    include/tfgen.h share/man/man1/tfgen.1 share/man/man5/tfgen.5; do
    [ -e "$root/usr/$f" ] || missing="$missing $f"
done
check "installed: binary, libraries, tfgen.pc, headers, man pages${missing:+ (missing:$missing)}" \
    [ -z "$missing" ]
(cd include/tfgen && ls) >"$tmp/headers.src"
(cd "$root/usr/include/tfgen" && ls) >"$tmp/headers.inst"
check "installed headers are exactly include/tfgen/*.h" cmp -s "$tmp/headers.src" "$tmp/headers.inst"
check "tfgen.pc has prefix=/usr" grep -qx 'prefix=/usr' "$lib/pkgconfig/tfgen.pc"

# pkg-config --define-prefix reads the prefix off the .pc file's place
# (DESTDIR/usr/lib/pkgconfig), so the staged tree is used as if installed.
pc() { PKG_CONFIG_PATH=$lib/pkgconfig pkg-config --define-prefix "$@" tfgen; }
want=$("$TFGEN" --version | sed 's/^tfgen //')
check "pkg-config --modversion tfgen is tfgen --version ($want)" [ "$(pc --modversion)" = "$want" ]
check "installed tfgen runs" "$root/usr/bin/tfgen" --output head --fmin 5 --fmax 5 --points 1 \
    --format tsv -o "$tmp/inst.tsv"

# Every public header compiles on its own, in strict C11, without src/.
bad=
for h in "$root"/usr/include/tfgen/*.h; do
    printf '#include <tfgen/%s>\n' "${h##*/}" >"$tmp/one.c"
    # shellcheck disable=SC2046 # pkg-config prints a list of flags
    $cc -std=c11 -Wall -Wextra -Werror $(pc --cflags) -c "$tmp/one.c" -o "$tmp/one.o" \
        2>>"$tmp/headers.log" || bad="$bad ${h##*/}"
done
check "each installed header compiles alone${bad:+ (not:$bad)}" [ -z "$bad" ]

# The build tree's example (make test built it) is the reference output.
"${BUILD:-build}/bode_head" >"$tmp/want.txt" 2>&1

# shellcheck disable=SC2046
if $cc $cflags -Wall -Wextra examples/bode_head.c $(pc --cflags --libs) -lm -o "$tmp/shared" \
    2>"$tmp/cc.log" && [ ! -s "$tmp/cc.log" ]; then
    ok "bode_head.c builds with pkg-config --cflags --libs tfgen, no warning"
else
    notok "bode_head.c builds with pkg-config --cflags --libs tfgen: $(head -n 1 "$tmp/cc.log")"
fi
check "shared: it needs libtfgen.so.0 and finds the installed one" sh -c \
    "LD_LIBRARY_PATH='$lib' ldd '$tmp/shared' | grep -q 'libtfgen.so.0 => $lib/libtfgen.so.0'"
LD_LIBRARY_PATH=$lib "$tmp/shared" >"$tmp/shared.txt" 2>&1
check "shared: its output is the build tree's" cmp -s "$tmp/want.txt" "$tmp/shared.txt"

# --static adds Requires.private and Libs.private; -l:libtfgen.a picks the
# archive where -ltfgen would find the shared library first.
# shellcheck disable=SC2046
if $cc $cflags examples/bode_head.c $(pc --cflags) $(pc --static --libs | sed 's/-ltfgen/-l:libtfgen.a/') \
    -lm -o "$tmp/static" 2>"$tmp/cc.log"; then
    ok "bode_head.c builds with pkg-config --static --libs tfgen"
else
    notok "bode_head.c builds with pkg-config --static --libs tfgen: $(head -n 1 "$tmp/cc.log")"
fi
check "static: it needs no libtfgen.so" sh -c "! ldd '$tmp/static' | grep -q libtfgen"
"$tmp/static" >"$tmp/static.txt" 2>&1
check "static: its output is the build tree's" cmp -s "$tmp/want.txt" "$tmp/static.txt"
