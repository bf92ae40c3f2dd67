# dfsph -- one top-level GNU Makefile.
#
#   make                 build bin/dfsph-solve (and the pipeline tools)
#   make deps            install the Debian packages the project needs (if missing)
#   make test            run the test suite (tests/run.sh)
#   make test SANITIZE=address,undefined   the same with sanitizers (own build dir)
#   make bench           benchmark table (bench/run.sh)
#   make check-arch      the default (AVX2) build gives the same bits as a portable one
#   make test-valgrind   the fast tests under valgrind memcheck (tests/valgrind.sh)
#   make catalogue       docs/bad-inputs.md from the tests that try bad inputs
#   make validate-poiseuille   convergence of the three Poiseuille flows (reports/validation/)
#   make validate-slot   the outlet as a slot: the debris's discharge at 4-32 particles across
#   make stability-map   where the scheme fails: variants x 3 scenes, classified (reports/validation/)
#   make validate-dambreak   Bingham block (cut-off, resolution) and Martin & Moyce (reports/validation/)
#   make validate-flume  the flume metrics at four resolutions: observed order, GCI; I25-H2 also with the
#                        tangential surface shift (reports/validation/)
#   make validate-paper  the I25 cases with one departure from the study at a time, 10 and 6.67 mm (reports/validation/)
#   make split-accuracy  the two split integrators at their time steps against RK4, I25-H2 at 5 mm (reports/validation/)
#   make acc-ensemble    the merged leapfrog (RKL2, RKL1) and variants against RK4 with round-off members, I25-H2 at 5 mm (~95 min)
#   make acc-every       the viscous sub-step every 2 and 4 steps against every step, the same way (~25 min)
#   make reference-theta25   the seven theta = 25 deg cases at 2.5 mm (fast path) against the study
#                        (docs/reference/)
#   make reference-theta15-35   the fourteen theta = 15 and 35 deg cases at 2.5 mm (fast path)
#                        (docs/reference/)
#   make reference-paper the 21 cases at the paper preset and their Table 2 (docs/reference/;
#                        ~2.5 h on 2 cores: docs/reference/paper.txt)
#   make reference-sweep `make sweep` (the paper preset) timed end to end from a fresh clone of HEAD,
#                        build included (docs/reference/sweep_paper.txt; ~2.5-3.2 h; resumes with SWEEP_DIR)
#   make reference-gci   I25, I25-H1, I25-H2 with a zone at the outlet at three levels (outlet at 5,
#                        2.5, 1.25 mm): the outlet metrics' GCI (docs/reference/gci.csv)
#   make refine-theta25  I25, I25-H0, I25-H2 at 1 cm and 5 mm, uniform and with a zone at half the
#                        spacing around the dam (docs/reference/; ~45 min)
#   make merge-theta25   the same zone runs at 1 cm and 5 mm without and with resolution.refine_merge
#                        (docs/reference/; ~1 h)
#   make work-share      the shares of I25-H2's debris at rest, near the outlet and in the slow film
#                        behind the front, 1 cm and 5 mm
#                        (reports/validation/; ~4 min)
#   make chart           speed against accuracy, flume and Bingham dam break (reports/validation/)
#   make sweep [PRESET=quick|paper]   the test program (configs/studies/test_program.cfg):
#                        build, init, run; run it again after any interruption to resume
#   make WERROR=1        warnings are errors (CI)
#   make fuzz [FUZZ_SECONDS=60]   build the libFuzzer targets (clang; build/fuzz/) and run
#                        each for FUZZ_SECONDS seconds; prints executions per target
#
# Objects go to build/ (build/san-<list>/ with SANITIZE); executables to bin/
# (build/san-<list>/bin/ with SANITIZE, so sanitized binaries never replace bin/).

SHELL := /bin/bash
CC ?= cc
CFLAGS ?= -O2 -g
# ARCH: auto (x86-64-v3, i.e. AVX2, where the build machine runs it; else portable),
# portable (no -march), or any -march value (e.g. native). The same bits either way
# (scripts/arch-flags.sh); auto is 7-14 % faster on the flume (docs/performance.md #20).
ARCH ?= auto
SANITIZE ?=
WERROR ?=
comma := ,

ifneq ($(SANITIZE),)
  BUILD := build/san-$(subst $(comma),-,$(SANITIZE))
  BIN := $(BUILD)/bin
  SAN_FLAGS := -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
else
  BUILD := build
  BIN := bin
  SAN_FLAGS :=
endif

PKGS := hdf5 libconfig sqlite3
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS := $(shell pkg-config --libs $(PKGS) 2>/dev/null)

ifeq ($(ARCH),auto)
  ARCH_FLAGS := $(shell ./scripts/arch-flags.sh $(CC))
else ifeq ($(ARCH),portable)
  ARCH_FLAGS :=
else
  ARCH_FLAGS := -march=$(ARCH)
endif

WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla
# -ffp-contract=off: no fused multiply-adds chosen by the compiler, so a value does
# not depend on whether a loop iteration ran in a vector or a scalar code path
# (results must not depend on the thread count, which moves those boundaries).
# -fno-math-errno: sqrt is the instruction, without a call that would set errno for a
# negative argument (none occurs), so the kernel loops vectorise; no result changes.
ALL_CFLAGS := -std=c11 -D_GNU_SOURCE -fopenmp -ffp-contract=off -fno-math-errno $(WARN) $(if $(WERROR),-Werror) \
              $(ARCH_FLAGS) $(CFLAGS) $(SAN_FLAGS) $(PKG_CFLAGS) -Isolver -MMD -MP
ALL_LDFLAGS := -fopenmp $(SAN_FLAGS) $(LDFLAGS)
LDLIBS := $(PKG_LIBS) -lm

SOLVER_SRC := $(filter-out solver/main.c,$(wildcard solver/*.c))
SOLVER_OBJ := $(SOLVER_SRC:%.c=$(BUILD)/%.o) $(BUILD)/version.o
LIB := $(BUILD)/libdfsph.a

TEST_SRC := $(filter-out tests/faultshim.c,$(wildcard tests/*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
# the LD_PRELOAD shim of tests/faults.sh: a shared object, never sanitized (under
# ASan the runtime is preloaded before it)
FAULTSHIM := $(BUILD)/tests/faultshim.so

# The pipeline (pipeline/): one folder per program, and what both use.
# pipeline/common/: text buffers and number formatting of dfsph-sweep and dfsph-post
COMMON_SRC := $(wildcard pipeline/common/*.c)
COMMON_OBJ := $(COMMON_SRC:%.c=$(BUILD)/%.o)
$(BUILD)/pipeline/%.o: ALL_CFLAGS += -Ipipeline/common

# dfsph-sweep, the batch driver (pipeline/sweep/): SQLite and libconfig, not the solver
# library (but its command-line convention, solver/cli.c, its file helpers,
# solver/fileutil.c, and the code version)
SWEEP_SRC := $(wildcard pipeline/sweep/*.c)
SWEEP_OBJ := $(SWEEP_SRC:%.c=$(BUILD)/%.o) $(COMMON_OBJ) $(BUILD)/solver/cli.o $(BUILD)/solver/fileutil.o \
             $(BUILD)/version.o
$(BUILD)/pipeline/sweep/%.o: ALL_CFLAGS += -Ipipeline/sweep

PROGRAMS := $(BIN)/dfsph-solve $(BIN)/dfsph-sweep

# dfsph-post (issue 5): the study's metrics, tables, figures and report
POST_SRC := $(wildcard pipeline/post/*.c)
POST_OBJ := $(POST_SRC:%.c=$(BUILD)/%.o) $(COMMON_OBJ)
$(BUILD)/pipeline/post/%.o: ALL_CFLAGS += -Ipipeline/post
PROGRAMS += $(BIN)/dfsph-post

# The fuzz targets (tests/fuzz/, docs/hardening.md), each also linked with a plain
# main() that replays the committed corpus and regression inputs (test fuzz_replay):
# normal compiler, normal SANITIZE flags, no libFuzzer.
FUZZ_TARGETS := config checkpoint monitors
FUZZ_POST_OBJ := $(filter-out $(BUILD)/pipeline/post/post_main.o,$(POST_OBJ))
REPLAY_BIN := $(FUZZ_TARGETS:%=$(BUILD)/tests/fuzz_replay_%)
REPLAY_OBJ := $(FUZZ_TARGETS:%=$(BUILD)/tests/fuzz/fuzz_%.o) $(BUILD)/tests/fuzz/replay.o $(BUILD)/tests/fuzz/common.o

.PHONY: all deps test test-valgrind bench check-arch clean docs catalogue validate-poiseuille validate-slot validate-dambreak validate-flume validate-paper split-accuracy acc-ensemble acc-every chart stability-map work-share reference-theta25 reference-theta15-35 reference-paper reference-sweep reference-gci refine-theta25 merge-theta25 sweep post fuzz fuzz-build FORCE
all: $(PROGRAMS) $(TEST_BIN) $(FAULTSHIM) $(REPLAY_BIN)

deps:
	./scripts/install-deps.sh

# The code version (git describe) goes into one generated file, rewritten only
# when it changes, so that a new commit does not rebuild everything.
VERSION := $(shell git describe --always --dirty --abbrev=12 2>/dev/null || echo unknown)
$(BUILD)/version.c: FORCE
	@mkdir -p $(@D)
	@echo 'const char *const dfsph_version_string = "$(VERSION)";' > $@.new
	@cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@

# The flags that shape the code (ARCH, CFLAGS; not -Werror) go into a file rewritten
# only when they change, and every object depends on it: other flags rebuild them all.
$(BUILD)/cflags: FORCE
	@mkdir -p $(@D)
	@echo '$(CC) $(filter-out -Werror,$(ALL_CFLAGS))' > $@.new
	@cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@

# V=1 shows the commands
Q := $(if $(V),,@)

$(BUILD)/version.o: $(BUILD)/version.c $(BUILD)/cflags
	@echo "  CC      $<"
	$(Q)$(CC) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/%.o: %.c $(BUILD)/cflags
	@mkdir -p $(@D)
	@echo "  CC      $<"
	$(Q)$(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(SOLVER_OBJ)
	@rm -f $@
	@echo "  AR      $@"
	$(Q)ar rcs $@ $^

$(BIN)/dfsph-solve: $(BUILD)/solver/main.o $(LIB)
	@mkdir -p $(@D)
	@echo "  LINK    $@"
	$(Q)$(CC) $(ALL_LDFLAGS) $^ $(LDLIBS) -o $@

$(BIN)/dfsph-post: $(POST_OBJ) $(LIB)
	@mkdir -p $(@D)
	@echo "  LINK    $@"
	$(Q)$(CC) $(ALL_LDFLAGS) $^ $(LDLIBS) -o $@

# the metrics tests link the pure metric functions
$(BUILD)/tests/test_metrics: $(BUILD)/tests/test_metrics.o $(BUILD)/pipeline/post/metrics.o $(LIB)
$(BIN)/dfsph-sweep: $(SWEEP_OBJ)
	@mkdir -p $(@D)
	@echo "  LINK    $@"
	$(Q)$(CC) $(ALL_LDFLAGS) $^ $(LDLIBS) -o $@

$(FAULTSHIM): tests/faultshim.c
	@mkdir -p $(@D)
	@echo "  CC      $@"
	$(Q)$(CC) -std=c11 -D_GNU_SOURCE $(WARN) $(if $(WERROR),-Werror) $(CFLAGS) -fPIC -shared $< -o $@ -ldl -lpthread

$(BUILD)/tests/fuzz/%.o: ALL_CFLAGS += -Ipipeline/post -Ipipeline/common -Itests/fuzz

$(BUILD)/tests/fuzz_replay_%: $(BUILD)/tests/fuzz/fuzz_%.o $(BUILD)/tests/fuzz/replay.o $(BUILD)/tests/fuzz/common.o \
                              $(FUZZ_POST_OBJ) $(LIB)
	@mkdir -p $(@D)
	@echo "  LINK    $@"
	$(Q)$(CC) $(ALL_LDFLAGS) $^ $(LDLIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIB)
	@mkdir -p $(@D)
	@echo "  LINK    $@"
	$(Q)$(CC) $(ALL_LDFLAGS) $^ $(LDLIBS) -o $@

# The README's commands do all set-up on a fresh Debian machine: install missing
# packages first, then build in a new make (the pkg-config flags are read when a
# make starts).
test:
	@./scripts/install-deps.sh
	@$(MAKE) --no-print-directory all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests SANITIZE=$(SANITIZE) ./tests/run.sh $(TESTS)

# the fast tests with every program under valgrind memcheck (tests/valgrind.sh)
test-valgrind:
	@./scripts/install-deps.sh valgrind
	@$(MAKE) --no-print-directory all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests SANITIZE=$(SANITIZE) ./tests/valgrind.sh $(TESTS)

bench: all
	BIN=$(BIN) ./bench/run.sh

# the default build (ARCH=auto) against a portable one: the same bits (scripts/check_arch.sh)
check-arch: all
	./scripts/check_arch.sh

# The test program as a restartable batch: results/test_program.db and
# results/test_program/<case>/. Interrupt it at any time; `make sweep` again resumes.
# A database made with one preset refuses another (dfsph-sweep init ... --force resets).
PRESET ?= paper
STUDY ?= test_program
SWEEP_RUN_FLAGS ?=
# After the runs, the post-processing (metrics, tables, figures, report). It also
# runs when some cases failed (dfsph-sweep exit 4: their metrics are NULL with the
# reason), not when the sweep was interrupted (75: run make sweep again).
sweep:
	@./scripts/install-deps.sh
	@$(MAKE) --no-print-directory all
	$(BIN)/dfsph-sweep init $(STUDY) $(PRESET)
	@st=0; $(BIN)/dfsph-sweep run $(STUDY) $(SWEEP_RUN_FLAGS) || st=$$?; \
	if [ $$st -eq 0 ] || [ $$st -eq 4 ]; then \
	    echo "$(BIN)/dfsph-post results/$(STUDY).db"; $(BIN)/dfsph-post results/$(STUDY).db || exit $$?; \
	    echo "make sweep: report in reports/$(STUDY)/report.md, tables in results/$(STUDY)/table2.md"; \
	fi; exit $$st

docs: $(BIN)/dfsph-solve
	$(BIN)/dfsph-solve --help-keys > docs/config-keys.md.tmp && mv docs/config-keys.md.tmp docs/config-keys.md

# Validation studies (issue 7), each run by dfsph-sweep into results/ (resumable) and
# written into its section of reports/validation/report.md
validate-poiseuille: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_poiseuille.sh

validate-slot: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_slot.sh

stability-map: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/stability_map.sh

work-share: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/work_share.sh

reference-theta25: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/reference_theta25.sh

reference-theta15-35: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/reference_theta15_35.sh

# issue 24: the test program's 21 cases at the paper preset and its Table 2 with bands
# into docs/reference/ (the runs of make sweep, resumable; docs/reference/paper.txt: the cost)
reference-paper: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/reference_paper.sh

# no `all`: the sweep builds in its own fresh clone
reference-sweep:
	./scripts/reference_sweep.sh

reference-gci: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/reference_gci.sh

refine-theta25: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/refine_theta25.sh

merge-theta25: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/merge_theta25.sh

validate-dambreak: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_dambreak.sh

validate-flume: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_flume.sh conv_flume
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_flume.sh conv_flume_zero

# issue 24: one departure from the study at a time, I25 cases at 10 and 6.67 mm
# (configs/studies/attrib_paper.cfg; 59 runs, ~3.5 h of one core)
validate-paper: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/validate_paper.sh

# issue 6: the split integrator's time-step sequence against RK4 (configs/studies/acc_split.cfg)
split-accuracy: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/split_accuracy.sh

acc-ensemble: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/acc_ensemble.sh

# numerics.viscous_every 2 and 4 against every step, round-off members (issue 25)
acc-every: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/acc_every.sh

# the chart needs the runs of validate-dambreak and validate-flume (it runs them
# first when they are missing: resumable) and its own variants (configs/studies/chart_flume.cfg)
chart: all
	BIN=$(BIN) TESTBIN=$(BUILD)/tests ./scripts/chart.sh

# docs/bad-inputs.md: the bad inputs the tests try, and what each gets
catalogue: all
	BIN=$(BIN) ./tests/catalogue.sh docs/bad-inputs.md

# make post STUDY=test_program: metrics, tables, figures and report of a study
post: $(BIN)/dfsph-post
	$(BIN)/dfsph-post results/$(STUDY).db

# ---------------------------------------------------------------- fuzzing
# Only `make fuzz` needs clang (with libFuzzer: Debian's libclang-rt-14-dev, which
# `install-deps.sh fuzz` installs); `make` and `make test` do not. The fuzz build
# compiles the solver library (less run.c, the run loop) and dfsph-post's readers
# again, instrumented, without OpenMP (one thread: deterministic, and no OpenMP
# runtime inside the fuzzer), into build/fuzz/.
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD := build/fuzz
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFLAGS := -std=c11 -D_GNU_SOURCE -ffp-contract=off $(WARN) -Wno-unknown-pragmas $(if $(WERROR),-Werror) \
               -O1 -g -fsanitize=fuzzer-no-link $(FUZZ_SAN) $(PKG_CFLAGS) -Isolver -Ipipeline/post -Ipipeline/common -Itests/fuzz -MMD -MP
FUZZ_LIB_SRC := $(filter-out solver/main.c solver/run.c,$(wildcard solver/*.c)) \
                $(filter-out pipeline/post/post_main.c,$(POST_SRC)) $(COMMON_SRC) tests/fuzz/common.c
FUZZ_LIB_OBJ := $(FUZZ_LIB_SRC:%.c=$(FUZZ_BUILD)/%.o) $(FUZZ_BUILD)/version.o
# checkpoint_raw, monitors_raw: fuzz_checkpoint.c, fuzz_monitors.c behind the
# checksum gate of sealed files (each seals its inputs); report-only in tests/fuzz/run.sh
FUZZ_RAW_TARGETS := checkpoint_raw monitors_raw
FUZZ_BIN := $(FUZZ_TARGETS:%=$(FUZZ_BUILD)/fuzz_%) $(FUZZ_RAW_TARGETS:%=$(FUZZ_BUILD)/fuzz_%)

$(FUZZ_BUILD)/%.o: %.c
	@mkdir -p $(@D)
	@echo "  CLANG   $<"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -c $< -o $@

$(FUZZ_BUILD)/version.o: $(BUILD)/version.c
	@mkdir -p $(@D)
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -c $< -o $@

$(FUZZ_BUILD)/fuzz_%: $(FUZZ_BUILD)/tests/fuzz/fuzz_%.o $(FUZZ_LIB_OBJ)
	@echo "  LINK    $@"
	$(Q)$(FUZZ_CC) -fsanitize=fuzzer $(FUZZ_SAN) $^ $(LDLIBS) -o $@

$(FUZZ_BUILD)/tests/fuzz/fuzz_%_raw.o: tests/fuzz/fuzz_%.c
	@mkdir -p $(@D)
	@echo "  CLANG   $< (behind the gate)"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -DFUZZ_BEHIND_GATE -c $< -o $@

fuzz-build: $(FUZZ_BIN)

fuzz:
	@./scripts/install-deps.sh fuzz
	@$(MAKE) --no-print-directory fuzz-build
	FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_BUILD=$(FUZZ_BUILD) ./tests/fuzz/run.sh $(FUZZ_TARGETS) $(FUZZ_RAW_TARGETS)

clean:
	rm -rf build bin

FORCE:

# test objects are intermediate files: keep them, so a second `make` does nothing
.SECONDARY:

-include $(SOLVER_OBJ:.o=.d) $(BUILD)/solver/main.d $(TEST_BIN:=.d) $(SWEEP_OBJ:.o=.d) $(POST_OBJ:.o=.d) \
         $(REPLAY_OBJ:.o=.d) $(wildcard $(FUZZ_BUILD)/*/*.d $(FUZZ_BUILD)/*/*/*.d)
