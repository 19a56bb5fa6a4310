# lagr: the one front door. `make help` lists every target.
#
# Orthogonal axes, one build folder each:
#   ARCH=x86_64|aarch64   (aarch64 on an x86 host cross-compiles and tests under qemu)
#   MODE=release|sanitize|tsan (sanitize: ASan + UBSan; tsan: ThreadSanitizer; both dynamic, tests only)
# Sources are discovered, never listed: every .cpp under src/ platform/ kernels/ tables/ is the
# product; test/<area>/**/*_test.cpp make the binary build/.../test/<area>_test; every folder
# tools/<name>/ with .cpp files makes the program build/.../tools/<name>.
.DEFAULT_GOAL := all
SHELL := /bin/bash

HOST_ARCH := $(shell uname -m)
ARCH ?= $(HOST_ARCH)
MODE ?= release

ifeq ($(ARCH),$(HOST_ARCH))
  CROSS :=
  RUN_WRAP :=
else ifeq ($(ARCH),aarch64)
  CROSS := aarch64-linux-gnu-
  RUN_WRAP := qemu-aarch64
else
  $(error ARCH=$(ARCH) is not supported (x86_64 or aarch64))
endif

ifeq ($(MODE),release)
  OUT := build$(if $(CROSS),/$(ARCH),)
else ifeq ($(MODE),sanitize)
  OUT := build/sanitize$(if $(CROSS),-$(ARCH),)
else ifeq ($(MODE),tsan)
  OUT := build/tsan$(if $(CROSS),-$(ARCH),)
else
  $(error MODE=$(MODE) is not supported (release, sanitize or tsan))
endif

CXX := $(CROSS)g++
OBJ := $(OUT)/obj

# Baseline ISA for everything but the kernels' vector files, which get their own flags below.
ifeq ($(ARCH),x86_64)
  ARCH_FLAGS := -march=x86-64-v2 -mtune=generic
  ISA_SKIP := %neon.cpp
else
  ARCH_FLAGS := -march=armv8-a
  ISA_SKIP := %avx2.cpp %avx512.cpp
endif

# Fixed-size message buffers truncate on purpose, so format-truncation is not an error.
WARN := -Wall -Wextra -Werror -Wno-format-truncation
INCLUDES := -Isrc -I. -Iplatform/include -isystem /usr/include/eigen3
DEFINES := -DEIGEN_MPL2_ONLY -DLAGR_ARCH_$(ARCH)
ifeq ($(MODE),sanitize)
  OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
  LINK_MODE := -fsanitize=address,undefined
else ifeq ($(MODE),tsan)
  OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=thread
  LINK_MODE := -fsanitize=thread
else
  OPT := -O2 -g0
  LINK_MODE := -static
endif
# Tests need not be static natively; under qemu a static binary needs no aarch64 sysroot.
SANITIZED := $(filter sanitize tsan,$(MODE))
TEST_LINK := $(if $(SANITIZED),$(LINK_MODE),$(if $(CROSS),-static,))
# V=1 echoes the full commands.
Q := $(if $(V),,@)
CXXFLAGS := -std=c++17 $(ARCH_FLAGS) $(OPT) $(WARN) $(INCLUDES) $(DEFINES) -MMD -MP
# The product never throws: errors are values (see src/core/status.h).
PRODUCT_FLAGS := -fno-exceptions
LIBS := -ljpeg -lpng16 -lz -lm -pthread

# Per-file ISA flags: only these files may contain vector intrinsics of that ISA.
$(OBJ)/%avx2.o: ISA_FLAGS := -mavx2 -mfma -mf16c
$(OBJ)/%avx512.o: ISA_FLAGS := -mavx512f -mavx512bw -mavx512dq -mavx512vl -mavx2 -mfma -mf16c
$(OBJ)/kernels/%.o: KERNEL_FLAGS := -O3

find_cpp = $(shell find $(1) -name '*.cpp' 2>/dev/null | LC_ALL=C sort)
obj_of = $(patsubst %.cpp,$(OBJ)/%.o,$(1))

PRODUCT_SRCS := $(filter-out $(ISA_SKIP) src/app/main.cpp,$(call find_cpp,src platform kernels tables))
PRODUCT_OBJS := $(call obj_of,$(PRODUCT_SRCS))
MAIN_OBJ := $(OBJ)/src/app/main.o

TEST_AREAS := $(shell find test -mindepth 2 -name '*_test.cpp' | cut -d/ -f2 | LC_ALL=C sort -u)
TEST_SUPPORT_OBJS := $(call obj_of,$(call find_cpp,test/support))
TEST_BINS := $(foreach a,$(TEST_AREAS),$(OUT)/test/$(a)_test)

TOOL_NAMES := $(shell find tools -mindepth 2 -maxdepth 2 -name '*.cpp' | cut -d/ -f2 | LC_ALL=C sort -u)
TOOL_BINS := $(foreach t,$(TOOL_NAMES),$(OUT)/tools/$(t))

GTEST_DIR := /usr/src/googletest/googletest
GTEST_LIB := $(OUT)/gtest/libgtest.a
comma := ,
GTEST_SAN := $(if $(filter sanitize,$(MODE)),-fsanitize=address$(comma)undefined,$(if $(filter tsan,$(MODE)),-fsanitize=thread))
DEPS_STAMP := $(OUT)/.deps-ok
DEPS_KIND := $(if $(CROSS),cross,native)

## all: build the release binary build/lagr (statically linked, checked)
all: $(OUT)/lagr

$(OUT)/lagr: $(PRODUCT_OBJS) $(MAIN_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) $(LINK_MODE) -o $@ $^ $(LIBS)
ifeq ($(SANITIZED),)
	@tools/check_static.sh $@ $(CROSS)
endif

$(OBJ)/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $<")
	$(Q)$(CXX) $(CXXFLAGS) $(KERNEL_FLAGS) $(ISA_FLAGS) $(if $(filter test/% tools/%,$<),,$(PRODUCT_FLAGS)) -c $< -o $@

$(DEPS_STAMP): tools/deps.sh
	@mkdir -p $(@D)
	@tools/deps.sh ensure $(DEPS_KIND)
	@touch $@

$(GTEST_LIB): | $(DEPS_STAMP)
	@mkdir -p $(@D)
	@echo "  GTEST   $@"
	$(Q)$(CXX) -std=c++17 $(ARCH_FLAGS) -O2 $(GTEST_SAN) -DGTEST_CAN_STREAM_RESULTS_=0 -w \
	  -I$(GTEST_DIR)/include -I$(GTEST_DIR) -c $(GTEST_DIR)/src/gtest-all.cc -o $(OUT)/gtest/gtest-all.o
	$(Q)$(CXX) -std=c++17 $(ARCH_FLAGS) -O2 -w -I$(GTEST_DIR)/include -c $(GTEST_DIR)/src/gtest_main.cc \
	  -o $(OUT)/gtest/gtest_main.o
	$(Q)$(CROSS)ar rcs $@ $(OUT)/gtest/gtest-all.o $(OUT)/gtest/gtest_main.o

define TEST_RULE
$(OUT)/test/$(1)_test: $(call obj_of,$(call find_cpp,test/$(1))) $(TEST_SUPPORT_OBJS) $(PRODUCT_OBJS) $(GTEST_LIB)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LINK    $$@")
	$(Q)$(CXX) $(TEST_LINK) -o $$@ $$(filter %.o,$$^) $(GTEST_LIB) $(LIBS)
endef
$(foreach a,$(TEST_AREAS),$(eval $(call TEST_RULE,$(a))))
# The HIL test runs the lagr binary as two processes; the app test's memory budget runs it once.
$(OUT)/test/hil_test: | $(OUT)/lagr
$(OUT)/test/app_test: | $(OUT)/lagr

define TOOL_RULE
$(OUT)/tools/$(1): $(call obj_of,$(call find_cpp,tools/$(1))) $(PRODUCT_OBJS)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LINK    $$@")
	$(Q)$(CXX) $(LINK_MODE) -o $$@ $$^ $(LIBS)
endef
$(foreach t,$(TOOL_NAMES),$(eval $(call TOOL_RULE,$(t))))

$(OBJ)/test/%.o: INCLUDES += -isystem $(GTEST_DIR)/include

## test: build and run every test binary; ends with `tests: N passed, N failed`
test: $(TEST_BINS)
	@tools/run_tests.sh "$(RUN_WRAP)" $(TEST_BINS)

## cross: build the static aarch64 binary build/aarch64/lagr
cross:
	@$(MAKE) --no-print-directory ARCH=aarch64 all

## test-cross: build the tests for aarch64 and run them under qemu-aarch64 (NEON kernels included)
test-cross:
	@$(MAKE) --no-print-directory ARCH=aarch64 test

## sanitize: build and run every test under ASan + UBSan
sanitize:
	@$(MAKE) --no-print-directory MODE=sanitize test

# The threaded pieces: the driving loop's long-range worker (also recorded, its schedule and the
# worker's map digest), the Linux vehicle io's device thread, the HIL simulator's render worker,
# the renderer's eye thread. TSan reports make a binary exit non-zero (a failure).
TSAN_FILTER := DrivingLoopThreaded*:LinuxVehicleIo*:RenderWorker*:ThreadedReplay*:StereoRenderer.ParallelEyes*
TSAN_BINS := $(OUT)/test/control_test $(OUT)/test/app_test $(OUT)/test/platform_test $(OUT)/test/log_test
TSAN_OPTS := halt_on_error=0 second_deadlock_stack=1 history_size=4

## tsan: build the threaded pieces' tests under ThreadSanitizer (build/tsan) and run them; same summary line
tsan:
	@$(MAKE) --no-print-directory MODE=tsan tsan-run

tsan-run: $(TSAN_BINS)
	@GTEST_FILTER='$(TSAN_FILTER)' TSAN_OPTIONS='$(TSAN_OPTS)' tools/run_tests.sh "" $(TSAN_BINS)

## bench: run the benchmarks, one machine-readable `bench: NAME=VALUE` line per figure
bench: $(OUT)/tools/bench
	@$(OUT)/tools/bench

## run: drive the default course in simulation (lagr run's defaults: wooded-path, long range on, 300 s at most; RUN_ARGS=... to add); pictures and summary land in ./out
RUN_ARGS ?=
run: $(OUT)/lagr
	@$(OUT)/lagr run --out out $(RUN_ARGS) || \
	  echo "make run: lagr run exited with status $$? (1: the goal was not reached in the time given; see the result line)"

## hil: hardware in the loop: lagr hil-sim and lagr run --platform linux as two processes (HIL_ARGS=...)
hil: $(OUT)/lagr
	@tools/hil/run_hil.sh --lagr $(OUT)/lagr $(HIL_ARGS)

## tools: build the offline tools (table generator, trainer, bench)
tools: $(TOOL_BINS)

## tables: regenerate the generated tables in tables/ and fail if they differ from the checked-in ones
tables: $(OUT)/tools/gen_tables
	@tools/check_tables.sh $(OUT)/tools/gen_tables

## train: retrain the DBN feature extractor (full recipe, ~15 min): tables/dbn_weights.*, tools/pictures/dbn_*.png
train: $(OUT)/tools/train_dbn
	$(OUT)/tools/train_dbn --recipe=full --out=tables --pictures=tools/pictures

PREFIX ?= /usr/local
SYSCONFDIR ?= /etc
UNITDIR ?= /etc/systemd/system
## install: install lagr, the default config (kept if present) and the systemd unit; PREFIX= DESTDIR= SYSCONFDIR= UNITDIR=
install: $(OUT)/lagr
	@tools/deploy/install.sh "$(OUT)/lagr" "$(DESTDIR)" "$(PREFIX)" "$(SYSCONFDIR)" "$(UNITDIR)"

## deps: install every Debian package the build needs (native and cross); run as root
deps:
	@tools/deps.sh install all

## clean: remove build outputs
clean:
	rm -rf build

include tools/fuzz/fuzz.mk

## help: list the targets
help:
	@echo "lagr make targets (ARCH=$(ARCH) MODE=$(MODE) -> $(OUT)):"
	@grep -hE '^## ' $(firstword $(MAKEFILE_LIST)) tools/fuzz/fuzz.mk | sed -e 's/^## /  /' -e 's/: /\t/' | expand -t 14

.PHONY: all test cross test-cross sanitize tsan tsan-run bench run hil tools tables train deps clean help install

-include $(shell find $(OBJ) -name '*.d' 2>/dev/null)
