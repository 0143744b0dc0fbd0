# libuavjam for flight hardware: Cortex-M4F (hard float), built with Debian's
# arm-none-eabi-gcc and newlib, tested in QEMU's mps2-an386 board (tests/m4/).
#   make m4          libuavjam.a for the M4, its symbol check, the test images, and the
#                    bit-identity image run in QEMU
#   make m4-bitcheck the golden vectors of every committed policy, random models and a
#                    closed-loop mission: the hashes of the x86 gcc, x86 clang, AVX2 and M4
#                    builds must be equal (part of make test)
#   make m4-bench    instructions per decision on the M4 (QEMU -icount: instructions, not cycles)
#   make m4-size     flash of the library and of one linked policy, RAM of the context, stack
#                    of uavjam_step on the M4, at M4_OPT (-Os, the flight build) and -O2 (m4-size-O2; both in make size)
APT_PACKAGES += gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm

M4_CC := arm-none-eabi-gcc
M4_AR := arm-none-eabi-ar
M4_NM := arm-none-eabi-nm
M4_SIZE := arm-none-eabi-size
M4_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
M4_OPT ?= -Os
M4_DIR := $(BUILD)/m4
M4_TESTFLAGS = -std=c99 -Wall -Wextra -Werror -Wno-unused-const-variable $(DETERMINISM) $(M4_OPT) $(M4_ARCH) \
  -ffunction-sections -fdata-sections $(INC) -Ilibuavjam/policies -Itests/m4 -Itools/bench
M4_LDFLAGS := $(M4_ARCH) -nostartfiles -T tests/m4/m4.ld --specs=nano.specs -Wl,--gc-sections
QEMU_M4 := qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -chardev stdio,id=uj0 \
  -semihosting-config enable=on,target=native,chardev=uj0
M4_TESTS := tests/m4/startup.c tests/m4/m4io.h tests/m4/golden.h tests/m4/m4.ld tools/bench/bench_inputs.h
M4_GOLDEN := tests/data/golden_none_d100.h tests/data/golden_test_q8.h tests/data/test_q8.h

# The library for the M4 in DIR with OPT (M4_DIR: M4_OPT; $(BUILD)/m4-O2: -O2, for make m4-size and m4-bitcheck).
# The flight build is -Os: library + one policy fit the 160 KiB flash budget (-O2 is 1.9 KiB over it) and the
# forward pass costs the same instructions (255,893 per decision against 255,399 at -O2; its kernel is intrinsics);
# the bits do not depend on the level (float32, -ffp-contract=off; m4-bitcheck runs both).
define M4_LIB_RULES
$(1)/obj/%.o: libuavjam/src/%.c $(LIB_HDRS) mk/m4.mk | $(1)/obj
	$(M4_CC) $(WARN_LIB) $(DETERMINISM) $(2) $(M4_ARCH) -ffunction-sections -fdata-sections $(INC) -c $$< -o $$@

$(1)/libuavjam.a: $(patsubst libuavjam/src/%.c,$(1)/obj/%.o,$(LIB_SRCS))
	rm -f $$@ && $(M4_AR) rcs $$@ $$^

$(1)/size/size_app.elf: tests/m4/size_app.c $(1)/libuavjam.a $(M4_DIR)/t/startup.o $(POLICY_HDRS) tests/m4/m4.ld
	mkdir -p $$(dir $$@) && $(M4_CC) -std=c99 -Wall -Wextra -Werror $(DETERMINISM) $(2) $(M4_ARCH) -ffunction-sections -fdata-sections \
	  $(INC) -Ilibuavjam/policies -Itests/m4 '-DUJ_POLICY_HEADER="$(SIZE_POLICY).h"' -DUJ_POLICY=uavjam_policy_$(SIZE_POLICY) \
	  -c $$< -o $$(dir $$@)size_app.o
	$(M4_CC) $(M4_LDFLAGS) -Wl,-Map=$$(dir $$@)size_app.map $$(dir $$@)size_app.o $(M4_DIR)/t/startup.o $(1)/libuavjam.a -lc -lgcc -o $$@

$(1)/size/ctx.o: $(LIB_HDRS)
	mkdir -p $$(dir $$@) && printf '#include "uavjam/uavjam.h"\nchar uj_size_ctx[sizeof(uavjam_ctx_t)];\nchar uj_size_scratch[sizeof(uavjam_policy_scratch_t)];\n' \
	  | $(M4_CC) -std=c99 $(M4_ARCH) $(INC) -x c -c - -o $$@

$(1)/size/su/.stamp: $(LIB_SRCS) $(LIB_HDRS)
	rm -rf $$(dir $$@) && mkdir -p $$(dir $$@) && cd $$(dir $$@) && for f in $(abspath $(LIB_SRCS)); do \
	  $(M4_CC) $(DETERMINISM) $(2) $(M4_ARCH) -I$(abspath libuavjam/include) -fstack-usage -fcallgraph-info=su -c $$$$f -o $$$$(basename $$$$f .c).o || exit 1; done
	touch $$@

m4-size$(3): $(1)/size/size_app.elf $(1)/size/ctx.o $(1)/size/su/.stamp
	@echo "== $(2)"; bash tests/m4/size.sh $(1)/size/size_app.elf $(1)/size/size_app.map $(1)/size/ctx.o $(1)/size/su $(SIZE_POLICY) $(PY)

$(1)/obj:
	mkdir -p $$@
endef
SIZE_POLICY ?= none_d100
$(eval $(call M4_LIB_RULES,$(M4_DIR),$(M4_OPT),))
$(eval $(call M4_LIB_RULES,$(BUILD)/m4-O2,-O2,-O2))
SIZE_EXTRA += m4-size m4-size-O2
BENCH_EXTRA += m4-bench

$(M4_DIR)/policies/registry.c: $(POLICY_HDRS) tools/build/gen_registry.sh | $(M4_DIR)/obj
	mkdir -p $(dir $@) && bash tools/build/gen_registry.sh $(POLICY_HDRS) > $@

$(M4_DIR)/t/%.o: tests/m4/%.c $(M4_TESTS) $(M4_GOLDEN) $(POLICY_HDRS) $(LIB_HDRS) | $(M4_DIR)/obj
	mkdir -p $(dir $@) && $(M4_CC) $(M4_TESTFLAGS) -c $< -o $@

$(M4_DIR)/t/registry.o: $(M4_DIR)/policies/registry.c $(POLICY_HDRS) $(LIB_HDRS)
	mkdir -p $(dir $@) && $(M4_CC) $(M4_TESTFLAGS) -c $< -o $@

M4_COMMON_OBJS := $(addprefix $(M4_DIR)/t/,startup.o golden_none_d100.o golden_test_q8.o registry.o)

$(M4_DIR)/bitcheck.elf: $(M4_DIR)/t/bitcheck.o $(M4_COMMON_OBJS) $(M4_DIR)/libuavjam.a
	$(M4_CC) $(M4_LDFLAGS) $^ -lc -lgcc -o $@

$(M4_DIR)/bench.elf: $(M4_DIR)/t/bench.o $(M4_COMMON_OBJS) $(M4_DIR)/libuavjam.a
	$(M4_CC) $(M4_LDFLAGS) $^ -lc -lgcc -o $@

m4-check-symbols: $(M4_DIR)/libuavjam.a ## The M4 library needs nothing from outside but memcpy/memset/memmove
	@NM=$(M4_NM) bash tools/build/check_symbols.sh $< $(ALLOWED_UNDEF)

m4: $(M4_DIR)/libuavjam.a m4-check-symbols $(M4_DIR)/bitcheck.elf $(M4_DIR)/bench.elf ## Cortex-M4F: libuavjam.a, symbol check, test images; runs the bit-identity image in QEMU
	timeout 300 $(QEMU_M4) -kernel $(M4_DIR)/bitcheck.elf

# The bit-identity check as one TAP executable for tools/build/run_tests.sh (the AVX2 build
# where the CPU has AVX2; mk/simd.mk is read after this file, so the test is repeated here).
M4_HAVE_AVX2 := $(if $(filter x86_64,$(shell uname -m)),$(shell grep -qw avx2 /proc/cpuinfo 2>/dev/null && echo 1))
M4_HOST_BITCHECK := $(BUILD)/release/bitcheck $(BUILD)/clang-release/bitcheck $(if $(M4_HAVE_AVX2),$(BUILD)/v3/bitcheck) \
  $(BUILD)/m4-O2/bitcheck

# The same image with the library built at -O2, run in QEMU by a wrapper (compared like a host build).
$(BUILD)/m4-O2/bitcheck.elf: $(M4_DIR)/t/bitcheck.o $(M4_COMMON_OBJS) $(BUILD)/m4-O2/libuavjam.a
	$(M4_CC) $(M4_LDFLAGS) $^ -lc -lgcc -o $@
$(BUILD)/m4-O2/bitcheck: $(BUILD)/m4-O2/bitcheck.elf mk/m4.mk
	printf '#!/bin/sh\nexec timeout 300 %s -kernel %s\n' '$(QEMU_M4)' '$<' > $@ && chmod +x $@
$(M4_DIR)/tests/m4_bitcheck: tests/m4/compare.sh mk/m4.mk | $(M4_DIR)/obj
	mkdir -p $(dir $@) && printf '#!/bin/sh\nexec bash tests/m4/compare.sh "%s" %s\n' \
	  '$(QEMU_M4) -kernel $(M4_DIR)/bitcheck.elf' '$(M4_HOST_BITCHECK)' > $@ && chmod +x $@

m4-test-build: m4-check-symbols $(M4_DIR)/bitcheck.elf $(M4_DIR)/bench.elf $(M4_HOST_BITCHECK) $(M4_DIR)/tests/m4_bitcheck
m4-bitcheck: m4-test-build ## Hashes of golden vectors, random models and a mission: x86 gcc = x86 clang = AVX2 = M4 (QEMU)
	$(M4_DIR)/tests/m4_bitcheck
TEST_EXTRA_BUILD += m4-test-build
TEST_EXTRA_BINS += $(M4_DIR)/tests/m4_bitcheck

# Host builds of the same program (x86 gcc release, x86-64-v3, clang): see mk/clang.mk for clang.
define M4_HOST_BITCHECK_RULE
$(BUILD)/$(1)/bitcheck: tests/m4/bitcheck.c tests/m4/golden_none_d100.c tests/m4/golden_test_q8.c tests/m4/host_io.c \
  $(M4_TESTS) $(M4_GOLDEN) $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a
	$(2) -std=c99 -Wall -Wextra -Werror -Wno-unused-const-variable $(DETERMINISM) $(3) $(INC) -Ilibuavjam/policies -Itests/m4 \
	  $$(filter-out tests/m4/startup.c,$$(filter %.c,$$^)) $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a -o $$@
endef
$(eval $(call M4_HOST_BITCHECK_RULE,release,$(CC),-O2))
$(eval $(call M4_HOST_BITCHECK_RULE,clang-release,$(or $(CLANG),clang),-O2))
ifeq ($(M4_HAVE_AVX2),1)
$(eval $(call M4_HOST_BITCHECK_RULE,v3,$(CC),-O2 -march=x86-64-v3))
endif

M4_BENCH_K ?= 10
M4_FWD_X86 := $(BUILD)/release/forward_count $(if $(M4_HAVE_AVX2),$(BUILD)/v3/forward_count)
$(BUILD)/release/forward_count $(BUILD)/v3/forward_count: $(BUILD)/%/forward_count: tools/bench/forward_count.c $(BUILD)/%/libuavjam.a \
  libuavjam/policies/none_d100.h tests/data/golden_none_d100.h
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror -Wno-unused-const-variable $(DETERMINISM) $(INC) -Ilibuavjam/policies -Itests/data \
	  $< $(BUILD)/$*/libuavjam.a -o $@
m4-bench: $(M4_DIR)/bench.elf $(M4_FWD_X86) ## Instructions per decision on the M4 (QEMU counts the library's instructions: not cycles), M4_BENCH_K decisions, beside x86
	@M4_OPT=$(M4_OPT) bash tools/bench/m4.sh $< $(M4_BENCH_K) $(M4_FWD_X86)

.PHONY: m4 m4-check-symbols m4-bitcheck m4-test-build m4-bench m4-size m4-size-O2
