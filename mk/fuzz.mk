# Fuzzing with clang's libFuzzer under ASan + UBSan (tests/fuzz/): the onboard API (fuzz_api),
# the node's wire checks and session logic (fuzz_node), the policy blob loader (fuzz_blob), the jammer
# feature builder (fuzz_jfeat).
#   make fuzz              each harness for FUZZ_SECONDS (default 600 s), then its figures
#   make fuzz FUZZ_SECONDS=3600   longer
#   make fuzz-seeds        regenerate the committed seed corpora (tests/fuzz/corpus/)
# make test runs each for FUZZ_SMOKE_SECONDS (default 30 s).
FUZZ_SECONDS ?= 600
FUZZ_SMOKE_SECONDS ?= 30
FUZZ_DIR := $(BUILD)/fuzz
FUZZ_SAN := -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero -fno-sanitize-recover=all
FUZZ_CFLAGS := -std=c99 -g -O1 $(FUZZ_SAN) $(DETERMINISM) -Wall -Wextra -Werror
FUZZ_NAMES := api node blob jfeat
FUZZ_BINS := $(addprefix $(FUZZ_DIR)/fuzz_,$(FUZZ_NAMES))

$(FUZZ_DIR)/obj/%.o: libuavjam/src/%.c $(LIB_HDRS) | $(FUZZ_DIR)/obj
	$(or $(CLANG),clang) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link $(INC) -c $< -o $@

$(FUZZ_DIR)/libuavjam.a: $(patsubst libuavjam/src/%.c,$(FUZZ_DIR)/obj/%.o,$(LIB_SRCS))
	rm -f $@ && $(AR) rcs $@ $^

$(FUZZ_DIR)/fuzz_api: tests/fuzz/fuzz_api.c tests/fuzz/fuzz_input.h tests/fuzz/test_model.h $(FUZZ_DIR)/libuavjam.a
	$(or $(CLANG),clang) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(INC) $< $(FUZZ_DIR)/libuavjam.a -lm -o $@

$(FUZZ_DIR)/fuzz_jfeat: tests/fuzz/fuzz_jfeat.c tests/fuzz/fuzz_input.h $(FUZZ_DIR)/libuavjam.a
	$(or $(CLANG),clang) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(INC) $< $(FUZZ_DIR)/libuavjam.a -lm -o $@

$(FUZZ_DIR)/fuzz_blob: tests/fuzz/fuzz_blob.c tests/fuzz/test_model.h $(FUZZ_DIR)/libuavjam.a
	$(or $(CLANG),clang) $(FUZZ_CFLAGS) -fsanitize=fuzzer $(INC) $< $(FUZZ_DIR)/libuavjam.a -lm -o $@

# The node: its core, the wire checks, the lcm-gen types and the policy registry, instrumented too.
FUZZ_NODE_SRCS = firmware_sim/node/node_core.c firmware_sim/lcm/wire.c $(LCM_C_SRCS) $(FUZZ_DIR)/registry.c
$(FUZZ_DIR)/registry.c: $(POLICY_HDRS) tools/build/gen_registry.sh | $(FUZZ_DIR)/obj
	bash tools/build/gen_registry.sh $(POLICY_HDRS) > $@

$(FUZZ_DIR)/fuzz_node: tests/fuzz/fuzz_node.c tests/fuzz/test_model.h $(FUZZ_NODE_SRCS) $(NODE_HDRS) $(LCM_STAMP) $(FUZZ_DIR)/libuavjam.a
	$(or $(CLANG),clang) $(FUZZ_CFLAGS) -Wno-unused-parameter -D_POSIX_C_SOURCE=200809L -fsanitize=fuzzer $(LCM_INC) $(INC_LCM) -Itests/fuzz \
	  $< $(FUZZ_NODE_SRCS) $(FUZZ_DIR)/libuavjam.a $(LCM_LIBS) -lm -o $@

$(FUZZ_DIR)/obj:
	mkdir -p $@

fuzz-build: $(FUZZ_BINS)

fuzz: deps fuzz-build ## Fuzz each harness (API, node wire/session, blob loader) for FUZZ_SECONDS (600) under ASan + UBSan
	bash tests/fuzz/run.sh $(FUZZ_SECONDS) $(FUZZ_DIR) $(FUZZ_BINS)

# The seed corpora: api and node from tests/fuzz/make_seeds.py, blob from fuzz_blob.c itself; jfeat has two
# committed seeds (an empty input and one plausible scene of in-range counts and values).
$(FUZZ_DIR)/write_seed_blob: tests/fuzz/fuzz_blob.c tests/fuzz/test_model.h $(BUILD)/release/libuavjam.a
	$(CC) -std=c99 -O1 -DUJ_FUZZ_WRITE_SEED $(INC) $< $(BUILD)/release/libuavjam.a -lm -o $@
fuzz-seeds: deps $(FUZZ_DIR)/write_seed_blob ## Regenerate the committed seed corpora tests/fuzz/corpus/
	rm -rf tests/fuzz/corpus/api tests/fuzz/corpus/node && mkdir -p tests/fuzz/corpus/blob
	$(PY) tests/fuzz/make_seeds.py tests/fuzz/corpus
	$(FUZZ_DIR)/write_seed_blob tests/fuzz/corpus/blob/test_model.ujpb

# make test: a smoke run of each harness as one TAP executable.
$(FUZZ_DIR)/tests/fuzz_smoke: tests/fuzz/run.sh mk/fuzz.mk | $(FUZZ_DIR)/obj
	mkdir -p $(dir $@) && printf '#!/bin/sh\nexec bash tests/fuzz/run.sh %s %s %s\n' \
	  '$(FUZZ_SMOKE_SECONDS)' '$(FUZZ_DIR)/smoke' '$(FUZZ_BINS)' > $@ && chmod +x $@
TEST_EXTRA_BUILD += fuzz-build $(FUZZ_DIR)/tests/fuzz_smoke
TEST_EXTRA_BINS += $(FUZZ_DIR)/tests/fuzz_smoke

.PHONY: fuzz fuzz-build fuzz-seeds
