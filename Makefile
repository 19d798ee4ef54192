# tfgen: frequency-domain analysis of lumped mass-spring-damper models.

# ---- settings -------------------------------------------------------------
CC       ?= cc
VERSION   = 0.1.0
PREFIX   ?= /usr/local
DESTDIR  ?=
BINDIR   ?= $(PREFIX)/bin
LIBDIR   ?= $(PREFIX)/lib
INCDIR   ?= $(PREFIX)/include
MANDIR   ?= $(PREFIX)/share/man
OPT      ?= -O2
WARN      = -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes \
            -Wmissing-prototypes -Wno-sign-conversion
CFLAGS   ?= $(OPT) -g
STD       = -std=c11 -D_DEFAULT_SOURCE
LAPACK_CFLAGS := $(shell pkg-config --cflags lapacke openblas 2>/dev/null)
LAPACK_LIBS   := $(shell pkg-config --libs lapacke openblas 2>/dev/null || echo -llapacke -lopenblas)
CMOCKA_LIBS   := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
# SuiteSparse KLU (sparse.c); Debian's 5.x ships no .pc files, 7.x does.
SUITESPARSE_CFLAGS := $(shell pkg-config --cflags klu 2>/dev/null || echo -I/usr/include/suitesparse)
SUITESPARSE_LIBS   := $(shell pkg-config --libs klu 2>/dev/null || \
                        echo -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig)
# make SANITIZE=1: AddressSanitizer + UndefinedBehaviorSanitizer, in build-san/
# (or BUILD-san/ with BUILD=...), never mixed with unsanitized objects.
BUILD    ?= build
# What the command line asked for, before SANITIZE renames it: a test that
# runs make again (tests/cli_install.sh) passes it back.
BUILD_ARG := $(BUILD)
ifeq ($(SANITIZE),1)
override BUILD := $(BUILD)-san
SANFLAGS  = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
else
SANFLAGS  =
endif
# ---------------------------------------------------------------------------

ALL_CFLAGS = $(STD) $(WARN) $(CFLAGS) $(SANFLAGS) -Iinclude -Isrc -I$(BUILD) $(LAPACK_CFLAGS) \
             $(SUITESPARSE_CFLAGS)
LDLIBS     = $(SUITESPARSE_LIBS) $(LAPACK_LIBS) -lm -pthread
# The library's objects are compiled once, position-independent, and go into
# both libtfgen.a and libtfgen.so.  On x86-64 PIC addresses data relative to
# the instruction pointer and costs little, and where tfgen and the tests link
# the archive the linker turns GOT and PLT references back into direct ones;
# a second, non-PIC object set would double the build on a small machine.
PIC        = -fPIC
SONAME     = libtfgen.so.0

# One folder a layer (include/tfgen.h lists them); the library is every
# source but the command line's.
LAYERS  = base model system numeric report plot
LIB_SRC = $(foreach l,$(LAYERS),$(wildcard src/$(l)/*.c))
CLI_SRC = $(wildcard src/cli/*.c)
LIB_OBJ = $(LIB_SRC:src/%.c=$(BUILD)/%.o) $(BUILD)/embedded.o
CLI_OBJ = $(CLI_SRC:src/%.c=$(BUILD)/%.o)
HEADERS = include/tfgen.h $(wildcard include/tfgen/*.h) $(foreach l,$(LAYERS) cli,$(wildcard src/$(l)/*.h))
TESTS   = $(patsubst tests/%.c,%,$(wildcard tests/test_*.c))

.PHONY: all test unit-test cli-test clean install fuzz bench bench-sparse memcheck figures
all: tfgen $(BUILD)/libtfgen.a $(BUILD)/libtfgen.so

# Objects depend on the Makefile too, since their flags are set here.
$(BUILD)/%.o: src/%.c $(HEADERS) Makefile | $(BUILD)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(PIC) -c $< -o $@

$(BUILD):
	mkdir -p $(BUILD)

# The paper's model and printed coefficients are compiled in, so an
# installed tfgen needs no data directory.
$(BUILD)/embed: tools/embed.c | $(BUILD)
	$(CC) $(STD) $(WARN) -O1 $< -o $@

$(BUILD)/embedded.c: $(BUILD)/embed data/seated12.model data/paper-coefficients.tsv
	$(BUILD)/embed $@ tf_embedded_seated12_model data/seated12.model \
	    tf_embedded_paper_coefficients data/paper-coefficients.tsv

$(BUILD)/embedded.o: $(BUILD)/embedded.c Makefile
	$(CC) $(STD) $(CFLAGS) $(SANFLAGS) $(PIC) -c $< -o $@

$(BUILD)/libtfgen.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

# The shared library records what it needs (LAPACKE, OpenBLAS, libm), so a
# program links it with -ltfgen alone; tfgen itself links the archive and
# needs no libtfgen.so at run time.
$(BUILD)/libtfgen.so: $(LIB_OBJ)
	$(CC) $(ALL_CFLAGS) -shared -Wl,-soname,$(SONAME) $^ $(LDLIBS) -o $@
	ln -sf libtfgen.so $(BUILD)/$(SONAME)

# write_pc FILE: pkg-config's file for the PREFIX given to make install, with
# libdir and includedir relative to it so that pkg-config --define-prefix
# can relocate an installed tree (one staged under DESTDIR, for instance).
# Requires.private names LAPACKE and OpenBLAS where they have .pc files,
# else Libs.private carries the plain -l flags the build used; SuiteSparse
# (KLU) is always given by its -l flags, since Debian's 5.x has no .pc file.
define write_pc
{ echo 'prefix=$(PREFIX)'; \
  echo 'libdir=$(patsubst $(PREFIX)/%,$${prefix}/%,$(LIBDIR))'; \
  echo 'includedir=$(patsubst $(PREFIX)/%,$${prefix}/%,$(INCDIR))'; \
  echo; \
  echo 'Name: tfgen'; \
  echo 'Description: frequency-domain analysis of lumped mass-spring-damper models'; \
  echo 'Version: $(VERSION)'; \
  echo 'Cflags: -I$${includedir}'; \
  echo 'Libs: -L$${libdir} -ltfgen'; \
  if pkg-config --exists lapacke openblas 2>/dev/null; then \
      echo 'Requires.private: lapacke openblas'; \
      echo 'Libs.private: $(SUITESPARSE_LIBS) -lm -pthread'; \
  else \
      echo 'Libs.private: $(SUITESPARSE_LIBS) $(LAPACK_LIBS) -lm -pthread'; \
  fi; } >$(1)
endef

# The tfgen program links KLU, LAPACKE and OpenBLAS statically where their
# archives link (Debian's -dev packages ship them): the shared OpenBLAS's
# relocations cost every process about 8 ms at start, as much as a
# 10^4-point Bode, and the tests start tfgen thousands of times.  OpenBLAS's
# Fortran parts need libgfortran, named by its soname because Debian keeps
# the libgfortran.so link in a compiler package this build does not need.
# Where the static link fails (no archives, another BLAS), the shared
# libraries are linked instead; make STATIC_DEPS=0 asks for them.
# Without the sanitizers (which need the dynamic loader) tfgen is first
# linked wholly static, libc and libgfortran included: on the virtual
# machine of doc/performance.md the dynamic loader's relocations and the
# copy-on-write faults of six shared libraries' data (20-30 us a page fault
# there) cost about 4 ms of CPU at every start, a tenth of a 10^5-point
# Bode.  Valgrind's memcheck cannot replace malloc in a static program, so
# make memcheck runs a dynamically linked copy.
STATIC_DEPS ?= 1
STATIC_LIBS  = -Wl,-Bstatic $(SUITESPARSE_LIBS) $(LAPACK_LIBS) -Wl,-Bdynamic \
               -l:libgfortran.so.5 -lm -pthread
ALL_STATIC_LIBS = -static $(SUITESPARSE_LIBS) $(LAPACK_LIBS) -lgfortran -lquadmath -lm -pthread
ifeq ($(STATIC_DEPS)$(SANITIZE),1)
link_tool = $(CC) $(ALL_CFLAGS) $^ $(ALL_STATIC_LIBS) -o $@ 2>/dev/null || \
            $(CC) $(ALL_CFLAGS) $^ $(STATIC_LIBS) -o $@ 2>/dev/null || \
            { echo "tfgen: static KLU/LAPACKE/OpenBLAS did not link; linking the shared ones"; \
              $(CC) $(ALL_CFLAGS) $^ $(LDLIBS) -o $@; }
else ifeq ($(STATIC_DEPS),1)
link_tool = $(CC) $(ALL_CFLAGS) $^ $(STATIC_LIBS) -o $@ 2>/dev/null || \
            { echo "tfgen: static KLU/LAPACKE/OpenBLAS did not link; linking the shared ones"; \
              $(CC) $(ALL_CFLAGS) $^ $(LDLIBS) -o $@; }
else
link_tool = $(CC) $(ALL_CFLAGS) $^ $(LDLIBS) -o $@
endif

tfgen: $(CLI_OBJ) $(BUILD)/libtfgen.a
	$(link_tool)

$(BUILD)/tfgen: $(CLI_OBJ) $(BUILD)/libtfgen.a
	$(link_tool)

$(BUILD)/test_%: tests/test_%.c tests/testutil.h $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) -Itests -DTFGEN_SRCDIR='"$(CURDIR)"' $< $(BUILD)/libtfgen.a \
	    $(CMOCKA_LIBS) $(LDLIBS) -o $@

# The example program, built as an outside program would be: the public
# headers alone (no -Isrc), linked with the shared library of the build tree.
$(BUILD)/bode_head: examples/bode_head.c $(BUILD)/libtfgen.so include/tfgen.h \
	    $(wildcard include/tfgen/*.h)
	$(CC) $(STD) $(WARN) $(CFLAGS) $(SANFLAGS) -Iinclude $< -L$(BUILD) -ltfgen \
	    -Wl,-rpath,$(abspath $(BUILD)) -lm -o $@

# Unit tests (cmocka), then the end-to-end tests of the built binary, the
# example and the installed tree; the last line is the summary
# "N passed, N failed".
test: $(TESTS:%=$(BUILD)/%) $(BUILD)/tfgen $(BUILD)/bode_head $(BUILD)/libtfgen.a \
	    $(BUILD)/libtfgen.so
	@OPENBLAS_NUM_THREADS=1 TFGEN=$(BUILD)/tfgen BUILD=$(BUILD) MAKE='$(MAKE)' \
	    TFGEN_MAKEVARS='BUILD=$(BUILD_ARG) SANITIZE=$(SANITIZE)' \
	    TFGEN_CFLAGS='$(SANFLAGS)' sh tests/run.sh $(TESTS)

clean:
	rm -rf build build-san tfgen

# make figures: the paper's Figures 20-23 from the built-in model into plots/
# (gnuplot scripts and data, by tfgen --figures), rendered to PNG and PDF
# where gnuplot is installed; the figures of the body on a rigid seat and on
# a cushion (motion inputs) in plots/rigid-seat/ and plots/seat-cushion/; and
# the tour's (doc/tour.md) evaluation of the shipped signal, plots/floor_evaluate.png
# (tfgen --signal --evaluate --plot).
figures: tfgen
	./tfgen --figures plots
	./tfgen --model data/seated12-rigid-seat.model --quantity acc \
	    --output head,lumbar,rel:pelvis:lumbar --figures plots/rigid-seat
	./tfgen --model data/seat-cushion.model --quantity acc --output seat,head,lumbar \
	    --figures plots/seat-cushion
	@if command -v gnuplot >/dev/null 2>&1; then \
	    for d in plots plots/rigid-seat plots/seat-cushion; do \
	        (cd $$d && for s in *.gp; do \
	            gnuplot -e 'term="pngcairo"' "$$s" && gnuplot -e 'term="pdfcairo"' "$$s" || exit 1; \
	        done) || exit 1; \
	    done && (cd plots && gnuplot -e 'printed=1' fig20_bode.gp) && \
	    ./tfgen --model data/seat-cushion.model --signal data/floor-signal.tsv --evaluate \
	        --plot $(BUILD)/floor >/dev/null && \
	    (cd $(BUILD)/floor && gnuplot evaluate.gp) && \
	    cp $(BUILD)/floor/evaluate.png plots/floor_evaluate.png && \
	    echo "figures: plots/*.png and plots/*.pdf rendered by gnuplot"; \
	else \
	    echo "figures: gnuplot not found; scripts and data are in plots/ but not rendered" \
	         "(install it: apt-get install gnuplot-nox)"; \
	fi

# make install [PREFIX=/usr/local] [DESTDIR=]: the binary, both libraries
# (libtfgen.so as the real file libtfgen.so.VERSION with the soname and
# development links), the public headers (include/ only: the headers in src/
# are internal), tfgen.pc and the man pages.
install: $(BUILD)/tfgen $(BUILD)/libtfgen.a $(BUILD)/libtfgen.so
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCDIR)/tfgen \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	cp $(BUILD)/tfgen $(DESTDIR)$(BINDIR)/tfgen
	cp $(BUILD)/libtfgen.a $(DESTDIR)$(LIBDIR)/libtfgen.a
	cp $(BUILD)/libtfgen.so $(DESTDIR)$(LIBDIR)/libtfgen.so.$(VERSION)
	ln -sf libtfgen.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libtfgen.so
	cp include/tfgen.h $(DESTDIR)$(INCDIR)/tfgen.h
	cp include/tfgen/*.h $(DESTDIR)$(INCDIR)/tfgen/
	$(call write_pc,$(DESTDIR)$(LIBDIR)/pkgconfig/tfgen.pc)
	cp doc/tfgen.1 $(DESTDIR)$(MANDIR)/man1/tfgen.1
	cp doc/tfgen.5 $(DESTDIR)$(MANDIR)/man5/tfgen.5

# make memcheck: the CLI tests with every tfgen run under valgrind memcheck
# (no errors, no leaks; tests/memcheck.sh, suppressions in tests/valgrind.supp).
memcheck: $(BUILD)/tfgen-memcheck $(BUILD)/bode_head
	sh tests/memcheck.sh $(BUILD)/tfgen-memcheck

$(BUILD)/tfgen-memcheck: $(CLI_OBJ) $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) $^ $(STATIC_LIBS) -o $@ 2>/dev/null || $(CC) $(ALL_CFLAGS) $^ $(LDLIBS) -o $@

# ---- benchmark -------------------------------------------------------------
# make bench: setup and per-frequency cost, accuracy against zgesv, growth
# with n, and the speed targets as ratios measured in one run.

# The clocks and process timings every benchmark shares.
BENCH_LIB = bench/benchlib.c bench/benchlib.h

$(BUILD)/bench: bench/bench.c $(BENCH_LIB) $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) $< bench/benchlib.c $(BUILD)/libtfgen.a $(LDLIBS) -o $@

# The signal benchmark: one hour at 1 kHz through the body on a cushion,
# three outputs with Wk, against a dense exponential a step, and the
# command line's memory at two lengths (bench/signal_bench.c).
$(BUILD)/signal_bench: bench/signal_bench.c $(BENCH_LIB) $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) $< bench/benchlib.c $(BUILD)/libtfgen.a $(LDLIBS) -o $@

# Then the sparse solve's part (make bench-sparse) and whole processes as
# users run them (bench/bench_tool.c: --peaks, --sweep and --response-peaks
# over --bode, the paper model against GNU Octave's freqresp where
# octave-cli is installed).  RESPONSE_PEAKS_LIMIT: seconds a
# --response-peaks run may take (0: that column is not run).
RESPONSE_PEAKS_LIMIT ?= 60
$(BUILD)/bench_tool: bench/bench_tool.c $(BENCH_LIB) $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) $< bench/benchlib.c $(BUILD)/libtfgen.a $(LDLIBS) -o $@

bench: $(BUILD)/bench $(BUILD)/signal_bench $(BUILD)/bench_sparse $(BUILD)/bench_tool $(BUILD)/tfgen
	OPENBLAS_NUM_THREADS=1 $(BUILD)/bench $(BUILD)/tfgen
	OPENBLAS_NUM_THREADS=1 $(BUILD)/signal_bench 3600000 $(BUILD)/tfgen
	OPENBLAS_NUM_THREADS=1 $(BUILD)/bench_sparse $(SPARSE_MAX) $(HESS_KERNEL_STATES)
	OPENBLAS_NUM_THREADS=1 $(BUILD)/bench_tool $(BUILD)/tfgen $(CURDIR) $(RESPONSE_PEAKS_LIMIT)

# make bench-sparse [SPARSE_MAX=1000000] [HESS_KERNEL_STATES=20000]: the
# sparse solve (sparse.h) against the Hessenberg path, its cost and memory
# against the number of masses.  At HESS_KERNEL_STATES the Hessenberg side
# is its work per frequency alone (6.4 GB at 20000 states, about a minute;
# 0: not run).
SPARSE_MAX ?= 1000000
HESS_KERNEL_STATES ?= 20000
$(BUILD)/bench_sparse: bench/bench_sparse.c $(BENCH_LIB) $(BUILD)/libtfgen.a
	$(CC) $(ALL_CFLAGS) $< bench/benchlib.c $(BUILD)/libtfgen.a $(LDLIBS) -o $@

bench-sparse: $(BUILD)/bench_sparse
	OPENBLAS_NUM_THREADS=1 $(BUILD)/bench_sparse $(SPARSE_MAX) $(HESS_KERNEL_STATES)

# ---- fuzzing (libFuzzer: Debian's clang) ----------------------------------
# make fuzz [FUZZ_SECONDS=60]: each target runs for FUZZ_SECONDS on a working
# corpus in $(BUILD)/fuzz/ seeded from fuzz/corpus/; a crash or leak stops
# make with the reproducer in $(BUILD)/fuzz/ (keep it in tests/fuzz-regress/).
# A unit slower than 60 s is a hang: --figures, 0.04 s normally, takes
# seconds under the sanitizers on a busy machine.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_DIR      = $(BUILD)/fuzz
# Absolute paths: fuzz_options runs in a scratch directory.
FUZZ_ABS      = $(abspath $(FUZZ_DIR))
FUZZ_FLAGS    = -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
                $(FUZZ_CMPLX)
# glibc defines C11's CMPLX only for GCC; clang has the same builtin.
FUZZ_CMPLX    = '-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))' \
                '-DCMPLXL(x,y)=__builtin_complex((long double)(x),(long double)(y))'
FUZZ_TARGETS  = fuzz_model fuzz_options

$(FUZZ_DIR):
	mkdir -p $(FUZZ_DIR)

$(FUZZ_DIR)/fuzz_model: fuzz/fuzz_model.c $(LIB_SRC) $(BUILD)/embedded.c $(HEADERS) | $(FUZZ_DIR)
	$(FUZZ_CC) $(STD) $(FUZZ_FLAGS) -Iinclude -Isrc $(LAPACK_CFLAGS) $(SUITESPARSE_CFLAGS) fuzz/fuzz_model.c \
	    $(LIB_SRC) $(BUILD)/embedded.c $(LDLIBS) -o $@

$(FUZZ_DIR)/fuzz_options: fuzz/fuzz_options.c $(CLI_SRC) $(LIB_SRC) $(BUILD)/embedded.c \
	    $(HEADERS) | $(FUZZ_DIR)
	$(FUZZ_CC) $(STD) $(FUZZ_FLAGS) -Iinclude -Isrc $(LAPACK_CFLAGS) $(SUITESPARSE_CFLAGS) -Dmain=tfgen_main \
	    fuzz/fuzz_options.c $(CLI_SRC) $(LIB_SRC) $(BUILD)/embedded.c $(LDLIBS) -o $@

fuzz: $(FUZZ_TARGETS:%=$(FUZZ_DIR)/%)
	@for t in $(FUZZ_TARGETS); do \
	    c=$${t#fuzz_}; mkdir -p $(FUZZ_DIR)/corpus-$$c || exit 1; \
	    echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	    OPENBLAS_NUM_THREADS=1 $(FUZZ_DIR)/$$t -max_total_time=$(FUZZ_SECONDS) -timeout=60 \
	        -rss_limit_mb=2048 -close_fd_mask=2 -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_ABS)/$$t- $(FUZZ_ABS)/corpus-$$c $(CURDIR)/fuzz/corpus/$$c \
	        $(CURDIR)/tests/fuzz-regress/$$c || exit 1; \
	done
