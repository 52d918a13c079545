# nms: the neuromuscular walking sandbox. Plain make; quiet unless V=1.
CC ?= cc
PREFIX ?= /usr/local
V ?= 0
Q := $(if $(filter 1,$(V)),,@)

PKGS := ode lua5.4 libcjson libedit egl glesv2 libpng freetype2
VERSION := 0.1.0

CFLAGS ?= -O2 -g
ALL_CFLAGS := $(CFLAGS) -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Wshadow \
          -Wstrict-prototypes -Wmissing-prototypes -ffp-contract=off -fno-fast-math \
          -MMD -MP -Iengine/sys -Imuscles -Iengine -Irender -Iengine/host \
          -DNMS_VERSION=\"$(VERSION)\" \
          $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
ALL_LDLIBS := $(LDLIBS) $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lm

BUILD ?= build

# MPI is optional (the "mpi" backend of nms.parallel.map, engine/host/lua_mpi.c):
# found through pkg-config's ompi or an mpicc wrapper; NMS_MPI=0 builds
# without. Its headers are -isystem so the warning flags judge only our code.
# $(BUILD)/mpi.flags records the choice, so finding or losing MPI rebuilds
# lua_mpi.o and relinks.
.DEFAULT_GOAL := all
NMS_MPI ?= auto
MPI_CFLAGS :=
MPI_LIBS :=
ifneq ($(NMS_MPI),0)
ifeq ($(shell pkg-config --exists ompi 2>/dev/null && echo y),y)
MPI_CFLAGS := -DNMS_HAVE_MPI $(patsubst -I%,-isystem %,$(shell pkg-config --cflags ompi))
MPI_LIBS := $(shell pkg-config --libs ompi)
else ifneq ($(shell command -v mpicc 2>/dev/null),)
MPI_CFLAGS := -DNMS_HAVE_MPI $(patsubst -I%,-isystem %,$(shell mpicc --showme:compile 2>/dev/null))
MPI_LIBS := $(shell mpicc --showme:link 2>/dev/null)
endif
endif
ALL_LDLIBS += $(MPI_LIBS)
MPI_STAMP := $(BUILD)/mpi.flags
$(shell mkdir -p $(BUILD) && (echo '$(MPI_CFLAGS) $(MPI_LIBS)' | cmp -s - $(MPI_STAMP) || \
  echo '$(MPI_CFLAGS) $(MPI_LIBS)' > $(MPI_STAMP)))
$(BUILD)/engine/host/lua_mpi.o: ALL_CFLAGS += $(MPI_CFLAGS)
$(BUILD)/engine/host/lua_mpi.o: $(MPI_STAMP)
# The layers (docs/CONVENTIONS.md "The layers"): at the bottom engine/sys
# (clock, files, number format, the field reader) and muscles (the laws);
# engine (the sim) on both, its Lua bindings engine/lua_* on it; render
# (figure, draw list, GL) apart, on nothing of ours; engine/host (CLI, Lua
# host, the glue that joins sim and render) on top of all.
# tests/lua/api/test_layers.lua checks the includes, test_layer_symbols.lua the
# symbols of the built objects. main.c is the program, the rest is libnms.a.
LIB_SRC := $(filter-out engine/host/main.c,$(wildcard engine/sys/*.c muscles/*.c engine/*.c render/*.c engine/host/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/*.c)
TEST_OBJ := $(TEST_SRC:%.c=$(BUILD)/%.o)

all: $(BUILD)/nms $(BUILD)/nms_test

# The compiler flags come from pkg-config when make reads this file, so a
# target that installs the packages (deps) must build in a second make that
# reads it afresh: demo, test, bench and paper run "$(MAKE) all" after deps.
# A plain "make" on a machine without the packages stops here, naming them.
PKG_MISSING := $(shell for p in $(PKGS); do pkg-config --exists $$p 2>/dev/null || printf '%s ' $$p; done)
BUILD_GOALS := $(filter-out deps clean demo test bench paper robustness check-asan,$(or $(MAKECMDGOALS),all))
ifneq ($(strip $(PKG_MISSING)),)
ifneq ($(BUILD_GOALS),)
$(error pkg-config finds no $(strip $(PKG_MISSING)): run "make deps" (as root it installs them), or "make demo" / "make test", which do it first)
endif
endif

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/libnms.a: $(LIB_OBJ)
	$(Q)rm -f $@ && ar rcs $@ $^

$(BUILD)/nms: $(BUILD)/engine/host/main.o $(BUILD)/libnms.a
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS)

$(BUILD)/nms_test: $(TEST_OBJ) $(BUILD)/libnms.a
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS)

# deps: install the Debian packages when root, else print the line to run
deps:
	$(Q)sh tools/deps.sh

SUBMAKE = $(MAKE) --no-print-directory BUILD=$(BUILD) all

test: deps
	$(Q)$(SUBMAKE)
	$(Q)sh tests/run.sh $(BUILD)

demo: deps
	$(Q)$(SUBMAKE)
	$(Q)sh tools/demo.sh $(BUILD)

bench: deps
	$(Q)$(SUBMAKE)
	$(Q)REF="$(REF)" sh tools/bench.sh $(BUILD)

paper: deps
	$(Q)$(SUBMAKE)
	$(Q)$(BUILD)/nms run scripts/paper.lua -D integration=explicit -D dt=0.0000078125 -D frames=1 -D report=1
	$(Q)$(BUILD)/nms run scripts/robot.lua -D report=1

# robustness: the four configurations x the committed gain sets,
# pushes by phase, steps, slopes, belt changes -> out/robustness/ and the
# measured section of docs/ROBUSTNESS.md. WORKERS=N to choose the workers.
robustness: deps
	$(Q)$(SUBMAKE)
	$(Q)$(BUILD)/nms run scripts/robustness.lua -D gains=seed_ref,ga_paper -D docs=1 $(if $(WORKERS),-D workers=$(WORKERS))

# check-asan: every test under ASan+UBSan+LSan. ASan and LSan reports go to one
# file per process (out/asan/asan.PID, log_path), so a report from a child nms
# is seen even when the test swallows the child's output or tolerates its
# failure (an optimiser worker's crash is a failed evaluation); UBSan reports
# (halt_on_error) are counted in every log the run wrote. Any report fails the
# check, except the one the tests cause on purpose: test_optimize kills its own
# worker with os.execute("kill -SEGV <pid>"), which ASan's SEGV handler reports
# with the signal arriving inside system() (do_system in frames #0-#3).
# intercept_tls_get_addr=0: LeakSanitizer's own walk of dynamic TLS can read a
# stale DTV entry of the dlopen'ed Mesa driver (seen: "DTLS 10 at
# 0xc05-0x1800001d07", then "Tracer caught signal 11" and a fatal LSan
# error at exit, depending only on heap layout: test_perturb with one more -D
# string); with it off LSan skips dynamic-TLS blocks as roots, which can only
# add reports, never hide one.
# (float-cast-overflow is not part of GCC's -fsanitize=undefined: it catches
# NaN or out-of-range doubles converted to integers.) build/asan/.flags holds
# the flags the objects were built with; a change rebuilds everything.
ASAN_SAN := -fsanitize=address,undefined,float-cast-overflow
ASAN_CFLAGS := -O1 -g $(ASAN_SAN) -fno-omit-frame-pointer
check-asan: deps
	$(Q)if [ "$$(cat build/asan/.flags 2>/dev/null)" != "$(ASAN_CFLAGS)" ]; then \
	  rm -rf build/asan && mkdir -p build/asan && echo "$(ASAN_CFLAGS)" > build/asan/.flags; fi
	$(Q)$(MAKE) --no-print-directory BUILD=build/asan CFLAGS="$(ASAN_CFLAGS)" \
	  LDFLAGS="$(ASAN_SAN)" all
	$(Q)rm -rf out/asan && mkdir -p out/asan out/tests && touch out/asan/.start; \
	ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0:log_path=$(abspath out/asan)/asan \
	  LSAN_OPTIONS=suppressions=$(abspath tests/lsan.supp) \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 NMS_QUICK=1 NMS_TIMEOUT_SCALE=10 \
	  sh -c 'sh tests/run.sh build/asan; echo $$? > out/asan/.rc' | tee out/asan/.run; \
	rc=$$(cat out/asan/.rc); n=0; \
	for f in out/asan/asan.*; do \
	  [ -f "$$f" ] || continue; \
	  if grep -q 'ERROR: AddressSanitizer: SEGV' "$$f" && \
	     grep -E '^ +#[0-3] ' "$$f" | grep -q ' in do_system '; then continue; fi; \
	  n=$$((n + 1)); echo "check-asan: report in $$f:"; head -n 40 "$$f"; \
	done; \
	logs=$$(find out/tests -path '*chromium-profile*' -prune -o -type f \( -name '*.log' -o -name '*.txt' \) -newer out/asan/.start -print); \
	u=$$(cat $$logs /dev/null | grep -c ': runtime error: '); \
	if [ "$$u" -ne 0 ]; then grep -l ': runtime error: ' $$logs; fi; \
	echo "check-asan: $$n ASan/LSan report(s), $$u UBSan report(s)"; \
	tail -n 1 out/asan/.run; \
	if [ "$$n" -ne 0 ] || [ "$$u" -ne 0 ]; then echo "check-asan: FAILED on sanitizer reports"; exit 1; fi; \
	exit $$rc

# fuzz: the mutation fuzzer over the shipped scenes and scripts
# (tests/fuzz/fuzz.lua); FUZZ_N inputs (default 10^6), crashes kept in
# tests/fuzz/crashes/ (replayed by make test). FUZZ_BUILD=build/asan fuzzes
# the sanitizer build (make check-asan builds it).
FUZZ_N ?= 1000000
FUZZ_SEED ?= 1
FUZZ_BUILD ?= $(BUILD)
fuzz: all
	$(Q)sh tools/fuzz.sh $(FUZZ_BUILD) $(FUZZ_N) $(FUZZ_SEED)

# install: what an installed nms needs: the binary in bin/, and in
# share/nms/ (where it finds its home: bin/../share/nms) the Lua library and
# scripts with the examples, the scenes, gain sets and regression scenes, the
# reference data, the docs help() reads and the README beside docs/ (its
# links are relative). A second install replaces them whole (no stale
# files). DESTDIR for staging; tests/lua/api/test_regress_lab.lua installs it.
SHARE := $(DESTDIR)$(PREFIX)/share/nms
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(SHARE)
	install -m 755 $(BUILD)/nms $(DESTDIR)$(PREFIX)/bin/nms
	rm -rf $(SHARE)/scripts $(SHARE)/scenes $(SHARE)/data $(SHARE)/docs
	cp -R scripts scenes data $(SHARE)/
	install -d $(SHARE)/docs
	install -m 644 docs/*.md $(SHARE)/docs/
	install -m 644 README.md $(SHARE)/

clean:
	rm -rf build

.PHONY: all deps test demo bench paper robustness check-asan fuzz install clean
-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(BUILD)/engine/host/main.d
