# The x86-64-v3 (AVX2) build of libuavjam: the int path's AVX2 kernel (libuavjam/src/policy.c,
# #if __AVX2__), bit-identical to the portable C. `make test` runs every CMocka suite in this
# build too when the CPU has AVX2 (else it says so and skips them); `make bench` times it beside
# the baseline build. -march=x86-64-v3 names an ISA level (Haswell and later), never -march=native.
ifeq ($(shell uname -m),x86_64)
OPT_v3 := -O2 -march=x86-64-v3
LIB_VEC_v3 := -fvect-cost-model=dynamic
LDFLAGS_v3 :=
$(eval $(call VARIANT_RULES,v3))

HAVE_AVX2 := $(shell grep -qw avx2 /proc/cpuinfo 2>/dev/null && echo 1)
ifeq ($(HAVE_AVX2),1)
BENCH_V3 := $(BUILD)/v3/bench_step
bench: $(BENCH_V3)
TEST_EXTRA_BUILD += $(addprefix $(BUILD)/v3/tests/,$(TEST_NAMES))
TEST_EXTRA_BINS += $(addprefix $(BUILD)/v3/tests/,$(TEST_NAMES))
else
$(info make: this CPU has no AVX2: the x86-64-v3 build of libuavjam is not tested here)
endif

$(BUILD)/v3/bench_step: tools/bench/step.c tools/bench/bench_inputs.h $(BUILD)/v3/libuavjam.a $(BUILD)/bench/none_d100_f32.h $(POLICY_HDRS)
	$(CC) -std=c99 $(OPT_v3) -Wall -Wextra -Werror $(DETERMINISM) $(INC) -Ilibuavjam/policies -Itests/data -Itools/bench -I$(BUILD)/bench $< $(BUILD)/v3/libuavjam.a -o $@
endif
