# libuavjam built with clang: release (-O2) and ASan + UBSan, every CMocka suite of tests/c
# run by make test in both (beside the GCC builds), and the bit-identity program of
# tests/m4/ (mk/m4.mk) in the release build. clang also builds the fuzz harnesses (mk/fuzz.mk).
APT_PACKAGES += clang libclang-rt-14-dev lld

CLANG ?= clang
OPT_clang-release := -O2
OPT_clang-asan := $(OPT_asan)
LDFLAGS_clang-release :=
LDFLAGS_clang-asan := $(LDFLAGS_asan)

define CLANG_RULES
$(BUILD)/$(1)/obj/%.o: libuavjam/src/%.c $(LIB_HDRS) mk/clang.mk | $(BUILD)/$(1)/obj
	$(CLANG) $(WARN_LIB) $(DETERMINISM) $(OPT_$(1)) -fPIC $(INC) -c $$< -o $$@

$(BUILD)/$(1)/libuavjam.a: $(patsubst libuavjam/src/%.c,$(BUILD)/$(1)/obj/%.o,$(LIB_SRCS))
	rm -f $$@ && $(AR) rcs $$@ $$^

$(BUILD)/$(1)/tests/%: tests/c/%.c tests/c/test_util.h $(BUILD)/$(1)/libuavjam.a | $(BUILD)/$(1)/tests
	$(CLANG) $(WARN_TEST) $(DETERMINISM) $(OPT_$(1)) $(INC) -Itests/c $$< $(BUILD)/$(1)/libuavjam.a -lcmocka -lm $(LDFLAGS_$(1)) -o $$@

$(BUILD)/$(1)/policies/registry.c: $(POLICY_HDRS) tools/build/gen_registry.sh | $(BUILD)/$(1)/policies
	bash tools/build/gen_registry.sh $(POLICY_HDRS) > $$@

$(BUILD)/$(1)/policies/registry.o: $(BUILD)/$(1)/policies/registry.c libuavjam/policies/registry.h $(LIB_HDRS)
	$(CLANG) $(WARN_LIB) $(DETERMINISM) $(OPT_$(1)) -fPIC $(INC) -Ilibuavjam/policies -c $$< -o $$@

$(BUILD)/$(1)/libujpolicies.a: $(BUILD)/$(1)/policies/registry.o
	rm -f $$@ && $(AR) rcs $$@ $$^

$(BUILD)/$(1)/obj $(BUILD)/$(1)/tests $(BUILD)/$(1)/policies:
	mkdir -p $$@

$(BUILD)/$(1)/tests/test_policy_q8: tests/data/test_q8.h tests/data/golden_test_q8.h tests/c/policy_golden.inc
$(BUILD)/$(1)/tests/test_policy_q16: libuavjam/policies/none_d100.h tests/data/golden_none_d100.h tests/c/policy_golden.inc
$(BUILD)/$(1)/tests/test_blob: $(POLICY_HDRS) $(wildcard libuavjam/policies/*.ujpb)
$(BUILD)/$(1)/tests/test_contract: libuavjam/policies/none_d100.h
tests-$(1): $(addprefix $(BUILD)/$(1)/tests/,$(TEST_NAMES))
endef
$(foreach v,clang-release clang-asan,$(eval $(call CLANG_RULES,$(v))))

.PHONY: tests-clang-release tests-clang-asan
TEST_EXTRA_BUILD += tests-clang-release tests-clang-asan
TEST_EXTRA_BINS += $(addprefix $(BUILD)/clang-release/tests/,$(TEST_NAMES)) $(addprefix $(BUILD)/clang-asan/tests/,$(TEST_NAMES))
