# vrsh — the vehicle–road shell.  `make`, `make check`, `make demo`, `make debug`,
# `make install PREFIX=... DESTDIR=...`, `make uninstall`, `make bench`, `make clean`.

PREFIX  ?= /usr/local
BINDIR  ?= $(PREFIX)/bin
MANDIR  ?= $(PREFIX)/share/man
SHAREDIR ?= $(PREFIX)/share/vrsh
VERSION := 0.1.0

PKGS    := lua5.4 gsl readline
# make MPI=1: the cluster build (Open MPI, cluster.c with VRSH_MPI) as
# ./vrsh-mpi, its objects in build-mpi/; the default build has no MPI
MPI     ?= 0
EXE     := vrsh
ifeq ($(MPI),1)
PKGS    += ompi-c
EXE     := vrsh-mpi
B       ?= build-mpi
MPI_DEF := -DVRSH_MPI
endif
DEBS    := liblua5.4-dev libgsl-dev libreadline-dev pkg-config gnuplot-nox tmux

CC      ?= cc
OPT     ?= -O2
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wwrite-strings
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
# without the packages a build says how to get them (instead of failing on
# lua.h): every object waits for the check
PKG_OK     := $(shell pkg-config --exists $(PKGS) 2>/dev/null && echo yes)
NEED_PKGS  := $(if $(PKG_OK),,need-packages)
# -ffp-contract=off: no multiply-add is fused, whatever CFLAGS add (a
# -march with FMA): the lanes and the one-run code must round alike
ALL_CFLAGS = -std=c99 $(OPT) $(WARN) -ffp-contract=off -pthread -D_DEFAULT_SOURCE -D_XOPEN_SOURCE=600 \
             -DVRSH_VERSION='"$(VERSION)"' $(MPI_DEF) -Isrc -I$(B) $(PKG_CFLAGS) $(CFLAGS)
ALL_LIBS   = $(PKG_LIBS) -lpthread -lm $(LDFLAGS)
# the C unit tests, the fuzz drivers and the benchmark core link the core
# against GSL (and MPI) only: a core file that called Lua or readline would
# fail to link there (the layers, enforced by the build)
CORE_PKGS  := gsl $(if $(filter 1,$(MPI)),ompi-c)
CORE_LIBS  = $(shell pkg-config --libs $(CORE_PKGS) 2>/dev/null) -lpthread -lm $(LDFLAGS)

B ?= build
# Files that include lua.h are main.c and l_*.c; everything else is the pure C core
# (model, roads, numerics), unit-tested without Lua.
LUA_SRC  := src/main.c $(wildcard src/l_*.c)
CORE_SRC := $(filter-out $(LUA_SRC),$(wildcard src/*.c))
LUA_OBJ  := $(LUA_SRC:src/%.c=$(B)/%.o)
CORE_OBJ := $(CORE_SRC:src/%.c=$(B)/%.o)
EMBED    := $(sort $(wildcard lua/*.lua lua/vehicles/*.lua)) man/vrsh-lua.7 man/vrsh.1 man/vrsh-model.7
CTESTS   := $(patsubst tests/c/%.c,$(B)/tests/%,$(wildcard tests/c/test_*.c))

.PHONY: all ctests debug check check-asan fuzz demo deps install uninstall clean bench need-packages mpi
all: $(EXE)

ifeq ($(MPI),1)
vrsh-mpi: $(LUA_OBJ) $(CORE_OBJ) $(B)/embedded.o
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(ALL_LIBS)
endif

vrsh: $(LUA_OBJ) $(CORE_OBJ) $(B)/embedded.o
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(ALL_LIBS)

$(B)/%.o: src/%.c $(wildcard src/*.h) | $(B)/.dir $(NEED_PKGS)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

# lanes.c, model.c, model_road.c, sim.c and test_lanes.c pass vectors between
# inlined static helpers; GCC notes that the ABI of such calls changed in GCC
# 4.6, which no call here crosses
$(B)/lanes.o $(B)/model.o $(B)/model_road.o $(B)/sim.o $(B)/tests/test_lanes: ALL_CFLAGS += -Wno-psabi

need-packages:
	@echo "vrsh: the build needs $(PKGS) with their headers, which pkg-config does not find;" >&2
	@echo "      'make deps' installs them (as root; Debian: $(DEBS))" >&2
	@exit 1

$(B)/embed: tools/embed.c | $(B)/.dir
	$(CC) -std=c99 -O2 -Wall -Wextra -o $@ $<

$(B)/embedded.c: $(B)/embed $(EMBED)
	$(B)/embed $@ $(EMBED)

$(B)/embedded.o: $(B)/embedded.c
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(B)/tests/%: tests/c/%.c $(CORE_OBJ) tests/c/ctest.h | $(B)/.dir
	$(CC) $(ALL_CFLAGS) -Itests/c -o $@ $< $(CORE_OBJ) $(CORE_LIBS)

$(B)/.dir:
	mkdir -p $(B)/tests && touch $@

# Sanitizer build: a separate tree so it never mixes with the -O2 objects.
SAN_OPT   := -O0 -g -fsanitize=address,undefined -fno-omit-frame-pointer
SAN_MAKE  = $(MAKE) --no-print-directory B=build-debug OPT='$(SAN_OPT)' LDFLAGS='-fsanitize=address,undefined'
debug:
	@$(SAN_MAKE) vrsh-debug
vrsh-debug: $(LUA_OBJ) $(CORE_OBJ) $(B)/embedded.o
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(ALL_LIBS)

# The fuzz corpus of the profile readers as a plain C test (no libFuzzer, no
# clang): tests/fuzz/regress.c feeds each file of tests/fuzz/corpus to the
# fuzz target.  `make fuzz [FUZZ_TIME=s]` runs libFuzzer itself (clang); new
# inputs and crashes go to tests/fuzz/out/ (not in git).
# Two targets: profile (the CSV, ERD and OpenCRG readers, corpus tests/fuzz/corpus) and
# strtod (the readers' fast number parser against strtod, corpus-strtod).
FUZZ_SRC := tests/fuzz/fuzz_profile.c
CTESTS   += $(B)/tests/test_fuzz_corpus $(B)/tests/test_fuzz_strtod_corpus
$(B)/tests/test_fuzz_corpus: tests/fuzz/regress.c $(FUZZ_SRC) $(CORE_OBJ) | $(B)/.dir
	$(CC) $(ALL_CFLAGS) -o $@ tests/fuzz/regress.c $(FUZZ_SRC) $(CORE_OBJ) $(CORE_LIBS)
$(B)/tests/test_fuzz_strtod_corpus: tests/fuzz/regress.c tests/fuzz/fuzz_strtod.c $(CORE_OBJ) | $(B)/.dir
	$(CC) $(ALL_CFLAGS) -DCORPUS='"tests/fuzz/corpus-strtod"' -o $@ tests/fuzz/regress.c tests/fuzz/fuzz_strtod.c $(CORE_OBJ) $(CORE_LIBS)

FUZZ_TIME   ?= 120
FUZZ_TARGET ?= profile
FUZZ_CC     ?= clang
FUZZ_FLAGS  := -std=c99 -g -O1 -D_DEFAULT_SOURCE -D_XOPEN_SOURCE=600 -Isrc \
               -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_CORE   := src/profile_io.c src/profile_csv.c src/profile_erd.c src/profile_sink.c src/crg.c src/lines.c \
               src/road.c src/interrupt.c
build-fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_CORE) src/profile_io.h src/profile_priv.h src/crg.h src/lines.h src/road.h
	@mkdir -p build-fuzz
	$(FUZZ_CC) $(FUZZ_FLAGS) -o $@ $< $(FUZZ_CORE) -lm
fuzz: build-fuzz/fuzz_$(FUZZ_TARGET)
	@mkdir -p tests/fuzz/out/$(FUZZ_TARGET)
	build-fuzz/fuzz_$(FUZZ_TARGET) -max_total_time=$(FUZZ_TIME) -max_len=4096 -rss_limit_mb=2048 -timeout=10 \
	    $(if $(filter profile,$(FUZZ_TARGET)),-dict=tests/fuzz/profile.dict) -artifact_prefix=tests/fuzz/out/ \
	    tests/fuzz/out/$(FUZZ_TARGET) tests/fuzz/$(if $(filter profile,$(FUZZ_TARGET)),corpus,corpus-$(FUZZ_TARGET))

# check and demo install missing packages first, then re-enter make so that
# pkg-config is consulted after the install.
check: deps
	@$(MAKE) --no-print-directory vrsh ctests
	@bash tests/run.sh

ctests: $(CTESTS)

# The whole suite under ASan + UBSan: vrsh-debug runs the Lua and shell tests,
# the C unit tests are rebuilt with the sanitizers.  Every ASan/LSan report
# (from any process, also one whose exit status a shell test ignores) lands in
# build-debug/san/ and fails the target; UBSan (which ignores log_path when
# linked with ASan) aborts the process, and run.sh fails a test whose stderr
# holds a report.
check-asan: deps
	@$(SAN_MAKE) vrsh-debug ctests
	@rm -rf build-debug/san && mkdir -p build-debug/san
	@san=$$(pwd)/build-debug/san; \
	ASAN_OPTIONS="detect_leaks=1:log_path=$$san/asan:$${ASAN_OPTIONS:-}" \
	UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:abort_on_error=1:$${UBSAN_OPTIONS:-}" \
	VRSH=./vrsh-debug TESTBIN=build-debug/tests bash tests/run.sh; rc=$$?; \
	if [ -n "$$(ls -A $$san)" ]; then \
	    echo "check-asan: sanitizer reports:"; cat $$san/*; exit 1; fi; \
	exit $$rc

deps:
	@bash tools/deps.sh $(DEBS)

demo: deps
	@$(MAKE) --no-print-directory vrsh
	./vrsh scenarios/paper.lua

# The benchmark (bench/RESULTS.md): bench.lua drives vrsh; clock.so gives it a
# wall clock, bench_core times the right-hand side alone.
BENCH_BIN := $(B)/bench/clock.so $(B)/bench/bench_core
bench: vrsh $(BENCH_BIN)
	./vrsh -q bench/bench.lua

$(B)/bench/clock.so: bench/clock.c | $(B)/.dir
	@mkdir -p $(B)/bench
	$(CC) $(ALL_CFLAGS) -fPIC -shared -o $@ $<

$(B)/bench/bench_core: bench/bench_core.c bench/paper_rhs.c bench/paper_rhs.h $(CORE_OBJ) | $(B)/.dir
	@mkdir -p $(B)/bench
	$(CC) $(ALL_CFLAGS) -Ibench -o $@ bench/bench_core.c bench/paper_rhs.c $(CORE_OBJ) $(CORE_LIBS)

install: vrsh
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man7 $(DESTDIR)$(SHAREDIR)/lua \
	    $(DESTDIR)$(SHAREDIR)/lua/vehicles $(DESTDIR)$(SHAREDIR)/scenarios
	install -m 755 vrsh $(DESTDIR)$(BINDIR)/vrsh
	install -m 644 man/vrsh.1 $(DESTDIR)$(MANDIR)/man1/vrsh.1
	install -m 644 man/vrsh-lua.7 $(DESTDIR)$(MANDIR)/man7/vrsh-lua.7
	install -m 644 man/vrsh-model.7 $(DESTDIR)$(MANDIR)/man7/vrsh-model.7
	install -m 644 lua/*.lua $(DESTDIR)$(SHAREDIR)/lua/
	install -m 644 lua/vehicles/*.lua $(DESTDIR)$(SHAREDIR)/lua/vehicles/
	install -m 644 scenarios/*.lua $(DESTDIR)$(SHAREDIR)/scenarios/

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/vrsh $(DESTDIR)$(MANDIR)/man1/vrsh.1 $(DESTDIR)$(MANDIR)/man7/vrsh-lua.7 \
	    $(DESTDIR)$(MANDIR)/man7/vrsh-model.7
	rm -rf $(DESTDIR)$(SHAREDIR)

clean:
	rm -rf build build-debug build-fuzz build-mpi vrsh vrsh-debug vrsh-mpi
