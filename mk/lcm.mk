# LCM: message types, onboard node, host simulator, replay, spy, demo, bench and tests
# (firmware_sim/README.md). LCM 1.5.3 comes from PyPI into the venv (requirements.txt):
# lcm-gen, liblcm, headers, lcm-logger, lcm-logplayer, lcm-spy and its jars.
APT_PACKAGES += default-jdk-headless iproute2

# Where pip put LCM (recursive: evaluated after `make deps` created the venv).
LCM_SITE = $(firstword $(wildcard $(VENV)/lib/python3*/site-packages))
LCM_BIN = $(LCM_SITE)/bin
LCM_INC = -I$(LCM_SITE)/include
LCM_LIBS = $(LCM_SITE)/lib/liblcm.so -Wl,-rpath,$(abspath $(LCM_SITE)/lib) -lpthread
LCM_TYPES := $(sort $(wildcard firmware_sim/lcmtypes/*.lcm))
LCM_GEN_DIR := $(BUILD)/lcm
LCM_C_NAMES := $(patsubst firmware_sim/lcmtypes/%.lcm,ujlcm_%,$(LCM_TYPES))
LCM_C_SRCS := $(addprefix $(LCM_GEN_DIR)/c/,$(addsuffix .c,$(LCM_C_NAMES)))
LCM_STAMP := $(LCM_GEN_DIR)/.gen-stamp
# C99 for the code that uses the C API of LCM; generated code gets no -Werror (not ours).
WARN_LCM_C := -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror -Wshadow
INC_LCM := $(INC) -Ilibuavjam/policies -I$(LCM_GEN_DIR)/c -Ifirmware_sim/lcm -Ifirmware_sim/node
NODE_CORE_SRCS := firmware_sim/node/node_core.c firmware_sim/lcm/wire.c
# firmware_sim/lcm/: the wire checks and what the three processes share (stop flag, clock, usage).
LCM_ROOM_NAMES := wire proc
NODE_HDRS := $(wildcard firmware_sim/node/*.h firmware_sim/lcm/*.h)
LCM_URL_TEST ?= udpm://239.255.76.67:7667?ttl=0

.PHONY: lcm-gen lcm-release lcm-asan spy spy-jar spy-deps spy-screenshot demo-lcm bench-lcm lcm-record lcm-test

$(LCM_STAMP): $(LCM_TYPES) | $(VENV)/.deps-stamp
	rm -rf $(LCM_GEN_DIR)/c $(LCM_GEN_DIR)/python $(LCM_GEN_DIR)/java && mkdir -p $(LCM_GEN_DIR)/c $(LCM_GEN_DIR)/python $(LCM_GEN_DIR)/java
	$(LCM_BIN)/lcm-gen -c --c-cpath $(LCM_GEN_DIR)/c --c-hpath $(LCM_GEN_DIR)/c $(LCM_TYPES)
	$(LCM_BIN)/lcm-gen -p --ppath $(LCM_GEN_DIR)/python $(LCM_TYPES)
	$(LCM_BIN)/lcm-gen -j --jpath $(LCM_GEN_DIR)/java $(LCM_TYPES)
	@touch $@
$(LCM_C_SRCS): $(LCM_STAMP)
lcm-gen: $(LCM_STAMP) ## Generate the C, Python and Java LCM types into build/lcm/

define LCM_VARIANT_RULES
$(BUILD)/$(1)/lcm/ujlcm_%.o: $(LCM_GEN_DIR)/c/ujlcm_%.c $(LCM_STAMP) | $(BUILD)/$(1)/lcm
	$(CC) -std=c99 -D_POSIX_C_SOURCE=200809L -w $(OPT_$(1)) $(LCM_INC) -I$(LCM_GEN_DIR)/c -c $$< -o $$@

$(BUILD)/$(1)/lcm/node_%.o: firmware_sim/node/node_%.c $(NODE_HDRS) $(LIB_HDRS) $(LCM_STAMP) | $(BUILD)/$(1)/lcm
	$(CC) $(WARN_LCM_C) $(DETERMINISM) $(OPT_$(1)) $(LCM_INC) $(INC_LCM) -c $$< -o $$@

$(addprefix $(BUILD)/$(1)/lcm/,$(addsuffix .o,$(LCM_ROOM_NAMES))): $(BUILD)/$(1)/lcm/%.o: firmware_sim/lcm/%.c $(NODE_HDRS) $(LIB_HDRS) $(LCM_STAMP) | $(BUILD)/$(1)/lcm
	$(CC) $(WARN_LCM_C) $(DETERMINISM) $(OPT_$(1)) $(LCM_INC) $(INC_LCM) -c $$< -o $$@

$(BUILD)/$(1)/lcm/libujlcm.a: $(addprefix $(BUILD)/$(1)/lcm/,$(addsuffix .o,$(LCM_C_NAMES) node_core $(LCM_ROOM_NAMES)))
	rm -f $$@ && $(AR) rcs $$@ $$^

$(BUILD)/$(1)/uj_node: $(BUILD)/$(1)/lcm/node_main.o $(BUILD)/$(1)/lcm/libujlcm.a $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a
	$(CC) $$(filter %.o %.a,$$^) $(LCM_LIBS) $(LDFLAGS_$(1)) -o $$@

$(BUILD)/$(1)/lcm:
	mkdir -p $$@
endef
$(foreach v,release asan,$(eval $(call LCM_VARIANT_RULES,$(v))))

lcm-release: $(BUILD)/release/uj_node ## uj_node, uj_host, lcm_replay (release)
lcm-asan: $(BUILD)/asan/uj_node

WORLD_OBJS_release = $(patsubst firmware_sim/world/%.cpp,$(BUILD)/release/world/%.o,$(WORLD_SRCS))
$(BUILD)/release/uj_host: firmware_sim/host/host.cpp $(NODE_HDRS) $(WORLD_OBJS_release) $(BUILD)/release/lcm/libujlcm.a $(BUILD)/release/libujpolicies.a $(BUILD)/release/libuavjam.a
	$(CXX) $(WARN_CXX) $(DETERMINISM) $(OPT_release) $(INC_WORLD) $(LCM_INC) -I$(LCM_GEN_DIR)/c -Ifirmware_sim/lcm -Ifirmware_sim/node $< \
	  $(filter %.o %.a,$^) $(LCM_LIBS) -o $@
lcm-release: $(BUILD)/release/uj_host

$(BUILD)/release/lcm_replay: firmware_sim/node/replay.c $(NODE_HDRS) $(BUILD)/release/lcm/libujlcm.a $(BUILD)/release/libujpolicies.a $(BUILD)/release/libuavjam.a
	$(CC) $(WARN_LCM_C) $(DETERMINISM) $(OPT_release) $(LCM_INC) $(INC_LCM) $< $(filter %.a,$^) $(LCM_LIBS) -o $@
lcm-release: $(BUILD)/release/lcm_replay

# Node logic without a network (release and ASan/UBSan), a CMocka suite like tests/c/.
define LCM_TEST_RULES
$(BUILD)/$(1)/tests/test_lcm_node_core: tests/lcm/test_node_core.c $(NODE_HDRS) $(BUILD)/$(1)/lcm/libujlcm.a $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a | $(BUILD)/$(1)/tests
	$(CC) $(WARN_LCM_C) $(DETERMINISM) $(OPT_$(1)) $(LCM_INC) $(INC_LCM) $$< $$(filter %.a,$$^) -lcmocka $(LCM_LIBS) $(LDFLAGS_$(1)) -o $$@
endef
$(foreach v,release asan,$(eval $(call LCM_TEST_RULES,$(v))))

# make test: the node logic (release + ASan) and the network suite (tests/lcm/run_net.sh).
lcm-test-build: $(BUILD)/release/uj_node $(BUILD)/release/uj_host $(BUILD)/release/lcm_replay $(BUILD)/asan/uj_node \
  $(BUILD)/release/tests/test_lcm_node_core $(BUILD)/asan/tests/test_lcm_node_core $(BUILD)/release/tests/lcm_net

# The network suite as one TAP executable for tools/build/run_tests.sh, with this build's paths.
$(BUILD)/release/tests/lcm_net: tests/lcm/run_net.sh mk/lcm.mk | $(BUILD)/release/tests
	printf '#!/bin/sh\nexec bash tests/lcm/run_net.sh "%s" "%s"\n' '$(BUILD)' '$(PY)' > $@ && chmod +x $@
.PHONY: lcm-test-build
TEST_EXTRA_BUILD += lcm-test-build
TEST_EXTRA_BINS += $(BUILD)/release/tests/test_lcm_node_core $(BUILD)/asan/tests/test_lcm_node_core $(BUILD)/release/tests/lcm_net

lcm-test: deps lcm-test-build ## LCM suites only: node logic (release, ASan) and the end-to-end network suite
	@for t in $(BUILD)/release/tests/test_lcm_node_core $(BUILD)/asan/tests/test_lcm_node_core; do CMOCKA_MESSAGE_OUTPUT=TAP $$t | grep -v '^ok' ; done
	$(BUILD)/release/tests/lcm_net

# Recording runs the host paced (LCM_RECORD_SPEED x real time, not thousands of steps a second);
# record.sh replays what it wrote and records again when the logger lost datagrams (exit 3).
LCM_RECORD_SPEED ?= 200
lcm-record: deps lcm-release ## Re-record the committed log tests/data/lcm_run.lcmlog (after a policy or library change; paced, LCM_RECORD_SPEED=200)
	UJ_LCM_SPEED=$(LCM_RECORD_SPEED) bash tools/lcm/record.sh $(BUILD) tests/data/lcm_run.lcmlog --episodes 1 --first-episode 3 --jammer continuous --run-id 1

lcm-figures: deps lcm-release ## The measured LCM figures with their commit: results/lcm.txt and the table of firmware_sim/README.md (demo, fresh-log replay, bench)
	$(PY) -m tools.lcm.figures $(BUILD)
.PHONY: lcm-figures

LCM_EPISODES ?= 20
LCM_SEED ?= 1000
LCM_JAMMER ?= none
LCM_HOST_ARGS ?= --episodes $(LCM_EPISODES) --seed $(LCM_SEED) --jammer $(LCM_JAMMER)
demo-lcm: deps lcm-release ## Node and host as two processes over LCM (loopback): SR/DR/TR/CR beside the in-process C path (LCM_EPISODES, LCM_SEED, LCM_JAMMER)
	@bash tools/lcm/run.sh demo $(BUILD) $(LCM_HOST_ARGS)

bench-lcm: deps lcm-release ## Round trip host->node->host per step over udpm loopback (median, p99) and steps/s, beside the in-process C path
	@bash tools/lcm/run.sh bench $(BUILD) --episodes 50 --seed $(LCM_SEED)

spy-jar: lcm-gen ## Java LCM types for lcm-spy: build/lcm/ujlcm_types.jar
	@bash tools/lcm/spy.sh jar $(BUILD)

spy: deps spy-jar ## Start lcm-spy with the project's types (LCM_URL=udpm://...; start node and host with the same URL)
	@bash tools/lcm/spy.sh spy $(BUILD) $(LCM_URL)

# The screenshots go under the build folder; SPY_SHOT_DIR=firmware_sim/host/doc replaces the
# committed ones (what firmware_sim/README.md shows). Xvfb is installed by spy-deps, not make deps
# (only the screenshots need it).
SPY_SHOT_DIR ?= $(BUILD)/lcm/doc
SPY_APT_PACKAGES := xvfb
spy-deps: ## Debian packages of the headless screenshots (Xvfb; root)
	@missing=""; for p in $(SPY_APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "spy-deps: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" != 0 ]; then echo "spy-deps: need root for apt-get (or install:$$missing)"; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

spy-screenshot: deps spy-deps spy-jar lcm-release ## Headless lcm-spy screenshots (Xvfb) into BUILD/lcm/doc/ (SPY_SHOT_DIR=firmware_sim/host/doc: replace the committed ones)
	@mkdir -p $(SPY_SHOT_DIR)
	UJ_SPY_CLICK_X=700 UJ_SPY_CLICK_Y=500 bash tools/lcm/spy.sh screenshot $(BUILD) $(SPY_SHOT_DIR)/spy_channels.png
	bash tools/lcm/spy.sh screenshot $(BUILD) $(SPY_SHOT_DIR)/spy_radio.png
