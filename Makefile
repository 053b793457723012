# railwear — GNU Make build.  User CFLAGS/LDFLAGS are appended, never replace ours.
CC       ?= cc
BUILD    ?= build
OPT      ?= -O2
PKGS     := gsl yaml-0.1 osmesa libpng freetype2
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS))
PKG_LIBS   := $(shell pkg-config --libs $(PKGS))
WARN     := -Wall -Wextra -Werror -Wshadow -Wpointer-arith -Wstrict-prototypes -Wmissing-prototypes -Wno-unused-parameter
BASE_CFLAGS := -std=c11 $(OPT) -g $(WARN) -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE \
               -Iinclude -I/usr/include/suitesparse $(PKG_CFLAGS) -fopenmp -MMD -MP
ALL_CFLAGS  := $(BASE_CFLAGS) $(EXTRA_CFLAGS) $(CFLAGS)
ALL_LDFLAGS := -fopenmp $(EXTRA_LDFLAGS) $(LDFLAGS)
LIBS     := $(PKG_LIBS) -lcholmod -lumfpack -lamd -lcolamd -lsuitesparseconfig -lm

LIB_SRC  := $(sort $(wildcard src/*/*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
MAIN_OBJ := $(BUILD)/src/main.o
LIBRW    := $(BUILD)/librailwear.a
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT := $(BUILD)/tests/support/rw_test_support.o
BENCH_SRC := $(sort $(wildcard tools/bench/bench_*.c))
BENCH_BIN := $(BENCH_SRC:tools/bench/%.c=$(BUILD)/bench/%)
SCALING_PLOT := $(BUILD)/bench/scaling_plot

.PHONY: all test asan asan-test debug bench docs data run clean valgrind-test validate
all: railwear

railwear: $(BUILD)/railwear
	cp $< $@.tmp && mv -f $@.tmp $@

$(BUILD)/railwear: $(MAIN_OBJ) $(LIBRW)
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(ALL_LDFLAGS) $(LIBS)

$(LIBRW): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT) $(LIBRW)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/support -o $@ $< $(TEST_SUPPORT) $(LIBRW) $(ALL_LDFLAGS) $(LIBS) -lcmocka

$(BUILD)/bench/%: tools/bench/%.c $(LIBRW)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -o $@ $< $(LIBRW) $(ALL_LDFLAGS) $(LIBS)

# Unit tests (one cmocka binary per module) then the integration scripts.
test: railwear $(TEST_BIN)
	@tools/run-tests.sh $(BUILD) $(TEST_BIN)

asan:
	$(MAKE) BUILD=build-asan OPT=-O1 EXTRA_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" EXTRA_LDFLAGS="-fsanitize=address,undefined" build-asan/railwear

# the sanitizer pass: every unit test and the integration scripts not marked
# "# pass: native" (RW_SANITIZER_PASS, tools/run-tests.sh), the diagnose suite on one
# pair of effects (RW_DIAGNOSE_SHORT); the native `make test` runs all of them in full
asan-test:
	RW_SANITIZER_PASS=1 RW_DIAGNOSE_SHORT=1 $(MAKE) BUILD=build-asan OPT=-O1 EXTRA_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" EXTRA_LDFLAGS="-fsanitize=address,undefined" RW_RAILWEAR=build-asan/railwear test-only

test-only: $(BUILD)/railwear $(TEST_BIN)
	@RW_RAILWEAR=$(BUILD)/railwear tools/run-tests.sh $(BUILD) $(TEST_BIN)

valgrind-test: railwear $(TEST_BIN)
	@RW_VALGRIND=1 tools/run-tests.sh $(BUILD) $(TEST_BIN)

debug:
	$(MAKE) BUILD=build-debug OPT="-O0 -g3" build-debug/railwear

bench: railwear $(BENCH_BIN) $(SCALING_PLOT)
	@RW_SCALING_PLOT=$(SCALING_PLOT) tools/bench/run.sh $(BENCH_BIN)

docs: railwear
	./railwear --help-config --markdown > docs/config.md.tmp && mv docs/config.md.tmp docs/config.md

data: railwear
	./railwear profile --generate-all data/profiles

run: railwear
	./railwear config/florence_tram.yaml

# every case of docs/validation.md, or only some: make validate CASES="vietnam_hsr crh2_wuhan_guangzhou"
validate: railwear
	tools/validate.sh $(CASES)

clean:
	rm -rf build build-asan build-debug build-fuzz railwear

include tools/fuzz/fuzz.mk

-include $(LIB_OBJ:.o=.d) $(MAIN_OBJ:.o=.d) $(TEST_SUPPORT:.o=.d)
