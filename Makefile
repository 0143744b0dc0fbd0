# libuavjam — one entry point. `make help` lists the targets.
#
# Variants build out of tree: build/release (-O2) and build/asan (-O1 -g,
# AddressSanitizer + UndefinedBehaviorSanitizer). The library is C99 with the
# strict warning set of the project; tests and tools are built against it.

SHELL := /bin/bash
.DEFAULT_GOAL := all

BUILD   ?= build
PREFIX  ?= /usr/local
VENV    ?= .venv
PY      := $(VENV)/bin/python
CC      := gcc
AR      := ar

LIB_SRCS := $(sort $(wildcard libuavjam/src/*.c))
LIB_HDRS := $(sort $(wildcard libuavjam/include/uavjam/*.h) $(wildcard libuavjam/src/*.h))
TEST_SRCS := $(sort $(wildcard tests/c/test_*.c))
TEST_NAMES := $(patsubst tests/c/%.c,%,$(TEST_SRCS))
POLICY_HDRS := $(filter-out libuavjam/policies/registry.h,$(sort $(wildcard libuavjam/policies/*.h)))
WORLD_SRCS := $(sort $(wildcard firmware_sim/world/*.cpp))
WORLD_HDRS := $(sort $(wildcard firmware_sim/world/*.h firmware_sim/world/*.hpp)) libuavjam/policies/registry.h
WTEST_SRCS := $(sort $(wildcard tests/world/test_*.cpp))
WTEST_NAMES := $(patsubst tests/world/%.cpp,%,$(WTEST_SRCS))
CXX     := g++

# Determinism: float32 only, no contraction into FMA, no fast-math. -fno-math-errno
# lets sqrtf compile to the IEEE instruction (no libm call, no errno).
DETERMINISM := -ffp-contract=off -fno-math-errno
WARN_LIB := -std=c99 -Wall -Wextra -Werror -pedantic -Wconversion -Wdouble-promotion -Wshadow \
            -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef
WARN_TEST := -std=c99 -Wall -Wextra -Werror -Wshadow -Wno-unused-parameter
INC := -Ilibuavjam/include
WARN_CXX := -std=c++17 -Wall -Wextra -Werror -Wshadow
INC_WORLD := $(INC) -Ilibuavjam/policies -I/usr/include/eigen3 -Ifirmware_sim/world

OPT_release := -O2
# The library's release objects also let GCC vectorise loops that need a scalar epilogue (the
# fixed-point dot products: SSE2 pmaddwd on the x86-64 baseline). Integer results are exact
# whatever the vector width; float loops are not reassociated (no -ffast-math), so the float
# path keeps its bits.
LIB_VEC_release := -fvect-cost-model=dynamic
LIB_VEC_asan :=
OPT_asan    := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero -fno-sanitize-recover=all
LDFLAGS_asan := -fsanitize=address,undefined,float-cast-overflow,float-divide-by-zero
LDFLAGS_release :=

# Symbols the library may take from outside: compiler-emitted memory helpers only.
ALLOWED_UNDEF := memcpy memset memmove

# Parts of the build kept in mk/*.mk (included at the end) add to these:
TEST_EXTRA_BUILD :=  # targets that make test builds first
TEST_EXTRA_BINS :=   # TAP executables that make test runs after the CMocka/C++ suites
BENCH_EXTRA :=       # targets that make bench runs after its own parts (before make size)
APT_PACKAGES := build-essential pkg-config valgrind libcmocka-dev libeigen3-dev nlohmann-json3-dev libglib2.0-0 python3-venv

.PHONY: golden-jammer bench-body qat qat-all paper export-one train-power train-fig9 policies-release policies-asan export policy-record train-none train-vj train-hst paper-ground world-release world-asan tests-release tests-asan all help deps test test-c test-py bench demo size install clean check-symbols check-source lib-release lib-asan

##@ Build
all: lib-release check-symbols check-source ## Build libuavjam.a and libuavjam.so (release) and check them

define VARIANT_RULES
$(BUILD)/$(1)/obj/%.o: libuavjam/src/%.c $(LIB_HDRS) | $(BUILD)/$(1)/obj
	$(CC) $(WARN_LIB) $(DETERMINISM) $(OPT_$(1)) $(LIB_VEC_$(1)) -fPIC $(INC) -c $$< -o $$@

$(BUILD)/$(1)/libuavjam.a: $(patsubst libuavjam/src/%.c,$(BUILD)/$(1)/obj/%.o,$(LIB_SRCS))
	rm -f $$@ && $(AR) rcs $$@ $$^

$(BUILD)/$(1)/libuavjam.so: $(patsubst libuavjam/src/%.c,$(BUILD)/$(1)/obj/%.o,$(LIB_SRCS))
	$(CC) -shared $(LDFLAGS_$(1)) -o $$@ $$^

$(BUILD)/$(1)/tests/%: tests/c/%.c tests/c/test_util.h $(BUILD)/$(1)/libuavjam.a | $(BUILD)/$(1)/tests
	$(CC) $(WARN_TEST) $(DETERMINISM) $(OPT_$(1)) $(INC) -Itests/c $$< $(BUILD)/$(1)/libuavjam.a -lcmocka -lm $(LDFLAGS_$(1)) -o $$@

$(BUILD)/$(1)/world/%.o: firmware_sim/world/%.cpp $(WORLD_HDRS) $(LIB_HDRS) | $(BUILD)/$(1)/world
	$(CXX) $(WARN_CXX) $(DETERMINISM) $(OPT_$(1)) -fPIC $(INC_WORLD) -c $$< -o $$@

$(BUILD)/$(1)/policies/registry.c: $(POLICY_HDRS) tools/build/gen_registry.sh | $(BUILD)/$(1)/policies
	bash tools/build/gen_registry.sh $(POLICY_HDRS) > $$@

$(BUILD)/$(1)/policies/registry.o: $(BUILD)/$(1)/policies/registry.c libuavjam/policies/registry.h $(LIB_HDRS)
	$(CC) $(WARN_LIB) $(DETERMINISM) $(OPT_$(1)) -fPIC $(INC) -Ilibuavjam/policies -c $$< -o $$@

$(BUILD)/$(1)/libujpolicies.a: $(BUILD)/$(1)/policies/registry.o
	rm -f $$@ && $(AR) rcs $$@ $$^

$(BUILD)/$(1)/libujworld.so: $(patsubst firmware_sim/world/%.cpp,$(BUILD)/$(1)/world/%.o,$(WORLD_SRCS)) $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a
	$(CXX) -shared $(LDFLAGS_$(1)) -o $$@ $$^

$(BUILD)/$(1)/tests/%: tests/world/%.cpp tests/world/cmocka_cxx.hpp $(patsubst firmware_sim/world/%.cpp,$(BUILD)/$(1)/world/%.o,$(WORLD_SRCS)) $(BUILD)/$(1)/libujpolicies.a $(BUILD)/$(1)/libuavjam.a | $(BUILD)/$(1)/tests
	$(CXX) $(WARN_CXX) $(DETERMINISM) $(OPT_$(1)) $(INC_WORLD) $$< $$(filter %.o %.a,$$^) -lcmocka $(LDFLAGS_$(1)) -o $$@

$(BUILD)/$(1)/obj $(BUILD)/$(1)/tests $(BUILD)/$(1)/world $(BUILD)/$(1)/policies:
	mkdir -p $$@

lib-$(1): $(BUILD)/$(1)/libuavjam.a $(BUILD)/$(1)/libuavjam.so
world-$(1): $(BUILD)/$(1)/libujworld.so
policies-$(1): $(BUILD)/$(1)/libujpolicies.a
tests-$(1): $(addprefix $(BUILD)/$(1)/tests/,$(TEST_NAMES) $(WTEST_NAMES))
endef
$(foreach v,release asan,$(eval $(call VARIANT_RULES,$(v))))

# The integer-path tests include generated models and their golden vectors (make export); v3 is the
# x86-64-v3 build of mk/simd.mk.
$(foreach v,release asan v3,$(BUILD)/$(v)/tests/test_policy_q8): tests/data/test_q8.h tests/data/golden_test_q8.h tests/c/policy_golden.inc
$(foreach v,release asan v3,$(BUILD)/$(v)/tests/test_policy_q16): libuavjam/policies/none_d100.h tests/data/golden_none_d100.h tests/c/policy_golden.inc

check-symbols: $(BUILD)/release/libuavjam.a ## Fail if the library needs anything but memcpy/memset/memmove (no heap, no stdio, no libm)
	@bash tools/build/check_symbols.sh $< $(ALLOWED_UNDEF)

check-source: ## Fail if libuavjam/ sources mention heap or stdio calls or include stdio/stdlib/math
	@if grep -nE '\b(malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts)\s*\(' -r libuavjam --include='*.c' --include='*.h'; then \
	  echo "check-source: heap or stdio call in libuavjam/"; exit 1; fi
	@if grep -nE '#\s*include\s*<(stdio|stdlib|math)\.h>' -r libuavjam --include='*.c' --include='*.h'; then \
	  echo "check-source: forbidden include in libuavjam/"; exit 1; fi
	@echo "check-source: no heap, stdio or libm in libuavjam/"

# Golden vectors of the jammer feature layout: written by a C generator against the release library
# (inputs stored in the header, so the test reads exactly what the generator fed it).
$(BUILD)/release/tools/gen_jammer_golden: tools/build/gen_jammer_golden.c tools/build/jfeat_pack.h $(BUILD)/release/libuavjam.a
	mkdir -p $(dir $@) && $(CC) -std=c99 -Wall -Wextra -Werror $(DETERMINISM) -O2 $(INC) -Itools/build $< $(BUILD)/release/libuavjam.a -o $@

golden-jammer: $(BUILD)/release/tools/gen_jammer_golden ## Regenerate tests/data/golden_features_jammer.h (jammer layout golden vectors)
	$< > tests/data/golden_features_jammer.h.tmp && mv tests/data/golden_features_jammer.h.tmp tests/data/golden_features_jammer.h

$(foreach v,release asan v3,$(BUILD)/$(v)/tests/test_features_jammer): tests/data/golden_features_jammer.h tools/build/jfeat_pack.h

SIZE_POLICY ?= none_d100
size: $(BUILD)/release/libuavjam.a ## Code/data/bss of libuavjam.a and of one linked policy ($(SIZE_POLICY)), RAM of the context, stack depth of uavjam_step
	@echo "== libuavjam.a (release objects)"; size -t $(BUILD)/release/obj/*.o | tail -n +1
	@mkdir -p $(BUILD)/size
	@printf '#include "$(SIZE_POLICY).h"\nconst uavjam_model_t *const uj_size_policy = &uavjam_policy_$(SIZE_POLICY);\n' > $(BUILD)/size/policy.c
	@$(CC) -std=c99 -O2 $(INC) -Ilibuavjam/policies -c $(BUILD)/size/policy.c -o $(BUILD)/size/policy_$(SIZE_POLICY).o
	@echo "== one policy linked: libuavjam/policies/$(SIZE_POLICY).h (weights, scales, multipliers as const data)"; size $(BUILD)/size/policy_$(SIZE_POLICY).o
	@printf '#include "uavjam/uavjam.h"\n#include <stdio.h>\nint main(void){printf("RAM: sizeof(uavjam_ctx_t) = %%zu bytes (of which forward-pass scratch %%zu), no other state\\n", sizeof(uavjam_ctx_t), sizeof(uavjam_policy_scratch_t));return 0;}\n' > $(BUILD)/size/sizeof.c
	@$(CC) $(INC) $(BUILD)/size/sizeof.c -o $(BUILD)/size/sizeof && $(BUILD)/size/sizeof
	@rm -rf $(BUILD)/size/su && mkdir -p $(BUILD)/size/su
	@cd $(BUILD)/size/su && for f in $(abspath $(LIB_SRCS)); do $(CC) $(WARN_LIB) $(DETERMINISM) $(OPT_release) $(LIB_VEC_release) -I$(abspath libuavjam/include) -fstack-usage -fcallgraph-info=su -c $$f -o $$(basename $$f .c).o || exit 1; done
	@$(PY) -m tools.build.stack_usage $(BUILD)/size/su uavjam_step uavjam_init_abi
	@for t in $(SIZE_EXTRA); do echo; $(MAKE) --no-print-directory $$t || exit 1; done

##@ Set-up
deps: $(VENV)/.deps-stamp ## Install Debian packages (root) and the Python venv from requirements.txt (idempotent)

$(VENV)/.deps-stamp: requirements.txt requirements-test.txt pyproject.toml setup.py training/uavjam_rl-gymnasium.pth $(wildcard mk/*.mk)
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" != 0 ]; then echo "deps: need root for apt-get (or install:$$missing)"; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements.txt
	$(PY) -m pip install -q --no-deps -r requirements-test.txt  # stable-baselines3 for tests/py/test_sb3.py, without touching torch
	$(PY) -m pip install -q --no-deps --no-build-isolation -e .  # the uavjam_rl package (training/uavjam_rl), editable, with its gymnasium .pth hook
	$(PY) -m pip install -q --no-deps pyrvo==0.4.3  # RVO2 as the ORCA test oracle only (its ir-sim dependency is not needed)
	$(PY) -m pip install -q -r requirements-matrix.txt  # Ray and rliable for tools/matrix only (no torch download)
	@touch $@

##@ Test
test: deps ## Set up, build both variants, run every CMocka and C++ suite (release + ASan/UBSan) and pytest; prints 'N passed, N failed'
	@$(MAKE) --no-print-directory all lib-asan world-release tests-release tests-asan $(TEST_EXTRA_BUILD)
	@bash tools/build/run_tests.sh $(BUILD) $(PY) $(foreach v,release asan,$(addprefix $(BUILD)/$(v)/tests/,$(TEST_NAMES) $(WTEST_NAMES))) $(TEST_EXTRA_BINS)

##@ Run
LCM ?=
demo: deps all world-release ## The mission through libuavjam's C path: committed policies, no jammer / jammer (0,0), 1000 episodes each; LCM=1 over LCM
ifeq ($(LCM),)
	$(PY) -m tools.demo --lib $(BUILD)/release/libujworld.so --channel-lib $(BUILD)/release/libuavjam.so --out results/demo
	$(PY) -m tools.paper.region_map --lib $(BUILD)/release/libuavjam.so --out results/demo
else
	$(MAKE) --no-print-directory demo-lcm
endif

BENCH_OUT ?= results/bench.txt
bench: deps all world-release $(BUILD)/release/bench_step ## One decision in C (int Q16/Q8, float; callgrind + ns) beside onnxruntime and PyTorch; LCM round trip; world env-steps/s vs numpy; size. Writes $(BENCH_OUT)
	@mkdir -p $(BUILD)/bench
	@set -o pipefail; { bash tools/bench/machine.sh; $(MAKE) --no-print-directory bench-body; } 2>&1 | tee $(BUILD)/bench/bench.txt
	@cp $(BUILD)/bench/bench.txt $(BENCH_OUT) && echo "make bench: wrote $(BENCH_OUT)"

# The parts of make bench, in order (mk/*.mk files append theirs to BENCH_EXTRA).
bench-body: $(BUILD)/release/bench_step
	@bash tools/bench/bench.sh $(BUILD)/release/bench_step $(BUILD)/bench/c_policy.json $(BENCH_V3)
	@echo; echo "== one decision at batch 1 on one core: C paths beside onnxruntime and PyTorch (tools/bench/policy.py)"
	@$(MAKE) --no-print-directory bench-policy C_JSON=$(BUILD)/bench/c_policy.json
	@echo; echo "== LCM: host -> node -> host round trip per step over udpm loopback, beside the in-process C path"
	@$(MAKE) --no-print-directory bench-lcm
	@echo; echo "== world: env-steps/s with random actions on one core, C world vs numpy baseline (tools/bench/numpy_baseline.py)"
	@$(PY) -m tools.bench.env --lib $(BUILD)/release/libujworld.so
	@for t in $(BENCH_EXTRA); do echo; $(MAKE) --no-print-directory $$t || exit 1; done
	@echo; $(MAKE) --no-print-directory size

# The float32 C reference of the committed policy (folded batch-norm), for the benchmark only.
$(BUILD)/bench/none_d100_f32.h: training/policies/none_d100/policy.pt training/uavjam_rl/export.py | deps
	$(PY) -m uavjam_rl.export --policy $< --name none_d100 --out $(BUILD)/bench/none_d100_q16_copy.h --float-header $@

$(BUILD)/release/bench_step: tools/bench/step.c tools/bench/bench_inputs.h $(BUILD)/release/libuavjam.a $(BUILD)/bench/none_d100_f32.h $(POLICY_HDRS)
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror $(DETERMINISM) $(INC) -Ilibuavjam/policies -Itests/data -Itools/bench -I$(BUILD)/bench $< $(BUILD)/release/libuavjam.a -o $@

paper: paper-ground paper-power paper-intelligent ## Every paper table and figure from the committed policies and logs (5000 episodes per row)

paper-ground: deps all world-release ## Paper Tables II, III, IV, VI, C path vs PyTorch, quality bar, generalisation, Figs. 3 a-d and 4 (TABLES=2,3,4,6,c,gen,nodes EPISODES=5000 OUT=results)
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m tools.paper.ground --episodes $(or $(EPISODES),5000) $(if $(TABLES),--tables $(TABLES)) $(if $(OUT),--out $(OUT))

RECORD_POLICIES ?= none_d100 vj_d100 hst_d100 none_d200 vj_d200 hst_d200 none_v3_long vj_v4 hst_v4
policy-record: deps all world-release ## Per-episode records of each committed policy (RECORD_POLICIES) on 200 episodes, in its own scenario and deadline, of none_d200 and vd2 against the jammer J2 on 50, and the scripted pilot's figure on 5000 (tests/data), checked by make test
	@set -e; for p in $(RECORD_POLICIES); do \
	  echo "policy-record: $$p"; \
	  $(PY) -m uavjam_rl.evaluate --policy training/policies/$$p/policy.pt --episodes 200 --seed 1000 --no-progress \
	    --per-episode tests/data/policy_$${p}_seed1000_200.csv; \
	  $(PY) -m uavjam_rl.evaluate --policy training/policies/$$p/policy.pt --episodes 200 --seed 1000 --no-progress \
	    --jammer continuous --jammer-pos 0 0 --per-episode tests/data/policy_$${p}_jam00_seed1000_200.csv; \
	done
	@set -e; for pair in none_d200:j2 vd2:j2; do p=$${pair%%:*}; j=$${pair##*:}; \
	  echo "policy-record: $$p against the intelligent jammer $$j"; \
	  $(PY) -m uavjam_rl.evaluate --policy training/policies/$$p/policy.pt --uav-jammer training/policies/$$j/$$j.ujpb \
	    --episodes 50 --seed 1000 --no-progress --per-episode tests/data/policy_$${p}_vs_$${j}_seed1000_50.csv; \
	done
	$(PY) -m uavjam_rl.rollout --episodes 5000 --seed 1000 --no-progress --record tests/data/pilot_seed1000_5000.json

# The committed ground-jamming policies (Tables II-IV, VI) come out of the experiment matrix (make matrix): seed
# PROMOTE_SEED of each configuration's matrix training becomes training/policies/<def>_$(GROUND) (teacher.pt = its
# policy_best.pt). GROUND=d200: scenario v2 (matrix policies none/vj/hst_d200); GROUND=v3: scenario v3
# (none/vj/hst_v3); GROUND=v4 PROMOTE_DEFS="vj hst": scenario v4 (vj/hst_v4, the defences the tables fly beside
# none_v3, the earlier 800k-step one); GROUND=v3_long PROMOTE_DEFS=none: none_v3_long, the no-defence policy the tables fly; seeds 1-3 of each.
PROMOTE_SEED ?= 1
GROUND ?= d200
GROUND_WHAT_d200 = scenario v2, deadline 200 s
GROUND_WHAT_v3 = scenario v3 (collision term alpha2 100, buffer 6 m), deadline 200 s
GROUND_WHAT_v4 = scenario v4 (v3 with the data term alpha1 2), deadline 200 s
GROUND_WHAT_v3_long = scenario v3, the ground recipe at 1.6M env steps (twice its budget), deadline 200 s
PROMOTE_DEFS ?= none vj hst
promote-ground: deps ## Copy the matrix's seed-$(PROMOTE_SEED) none/vj/hst_$(GROUND) trainings (GROUND=d200|v3|v4|v3_long) to training/policies/<def>_$(GROUND) (then make qat NAME=...)
	@test -n "$(GROUND_WHAT_$(GROUND))" || { echo "promote-ground: GROUND must be d200, v3, v4 or v3_long (got '$(GROUND)')" >&2; exit 2; }
	@set -e; for d in $(PROMOTE_DEFS); do \
	  case $$d in none) w="the no-defence D3QN policy";; vj) w="the VJ-defence D3QN policy (virtual 1e-3/3 W jammer at (0,0) in training only)";; \
	    hst) w="the HST-defence D3QN policy (SINR threshold 3.9 in training, tested at 3.5)";; esac; \
	  $(PY) -m tools.promote --matrix $${d}_$(GROUND)_s$(PROMOTE_SEED) --store $(MATRIX_STORE) --name $${d}_$(GROUND) --force --what "$$w; $(GROUND_WHAT_$(GROUND))" \
	    --made-by "make matrix (tools/matrix/matrix.toml: $${d}_$(GROUND), seed $(PROMOTE_SEED))" \
	    --note "The matrix trained seeds 1-3 of this configuration; seed $(PROMOTE_SEED) is committed (chosen before any test, by number), the others give the spread over seeds in the tables (make matrix-stats)."; \
	done

# Training recipes of the trainer (python -m uavjam_rl.train --help lists their values): ground makes
# none/vj/hst_d200 (scenario v2), ground-d100 made the v1 none/vj/hst_d100, power-d100 the Table V policies, fig9 the Fig. 9 logs. TRAIN_WALL_S=s overrides the
# recipe's wall-time limit, FIG9_STEPS=n the Fig. 9 env-step budget.
SEED ?= 1
TRAIN_OPTS = --seed $(SEED) $(if $(TRAIN_WALL_S),--max-wall-s $(TRAIN_WALL_S))
train-none: deps world-release ## Train the no-defence D3QN policy (recipe ground: oracle demonstrations, then D3QN; 800k env steps, about 15-20 min on one core) into training/runs/none_d200_s$(SEED)
	$(PY) -m uavjam_rl.train --recipe ground --defence none $(TRAIN_OPTS) --out training/runs/none_d200_s$(SEED)

train-vj: deps world-release ## Train the VJ-defence policy (virtual 1e-3/3 W jammer at (0,0) in training; recipe ground) into training/runs/vj_d200_s$(SEED)
	$(PY) -m uavjam_rl.train --recipe ground --defence vj $(TRAIN_OPTS) --out training/runs/vj_d200_s$(SEED)

train-hst: deps world-release ## Train the HST-defence policy (SINR threshold 3.9 in training; recipe ground) into training/runs/hst_d200_s$(SEED)
	$(PY) -m uavjam_rl.train --recipe ground --defence hst $(TRAIN_OPTS) --out training/runs/hst_d200_s$(SEED)

train-v1: deps world-release ## Re-make a v1 policy (DEF=none|vj|hst; recipe ground-d100: scenario v1, 100 s, 30 min) into training/runs/$(DEF)_d100_s$(SEED)
	$(PY) -m uavjam_rl.train --recipe ground-d100 --defence $(DEF) $(TRAIN_OPTS) --out training/runs/$(DEF)_d100_s$(SEED)

# Paper Table V: node power 10^-1.8 / 10^-1.6 W, no defence and HST in scenario v2 (recipe power = ground's schedule at
# the other node power). The committed ones come out of the experiment matrix (make matrix ONLY=p1; make promote-power).
train-power: deps world-release ## One Table V policy by hand (P=p18|p16, DEF=none|hst; recipe power: ground's schedule, scenario v2) into training/runs/$(DEF)_$(P)_d200_s$(SEED)
	$(PY) -m uavjam_rl.train --recipe power --defence $(DEF) --scenario firmware_sim/world/scenario_node_power_$(P)_d200.json \
	  $(TRAIN_OPTS) --out training/runs/$(DEF)_$(P)_d200_s$(SEED)

promote-power: deps ## Copy the matrix's Table V trainings to training/policies/<def>_<p>_d200 (then make qat NAME=...)
	@set -e; for d in none hst; do for p in p18 p16; do \
	  case $$d in none) w="the no-defence D3QN policy";; hst) w="the HST-defence D3QN policy (SINR threshold 3.9 in training, tested at 3.5)";; esac; \
	  case $$p in p18) pw="10^-1.8 W";; p16) pw="10^-1.6 W";; esac; \
	  $(PY) -m tools.promote --matrix $${d}_$${p}_d200_s1 --store $(MATRIX_STORE) --name $${d}_$${p}_d200 --force --what "$$w trained at node power $$pw (paper Table V); scenario v2, deadline 200 s" \
	    --made-by "make matrix (tools/matrix/matrix.toml: $${d}_$${p}_d200, trainer recipe power, seed 1)" \
	    --note "One training seed (Table V is one seed in the matrix); test episodes (seed 1000) played no part in any choice."; \
	done; done

# Paper Fig. 9 counterpart: DQN / DDQN / D3QN in the HST setting of scenario v2, the same 500k env-step budget. The
# figure reads the matrix's trainings (make matrix ONLY=fig9); this target makes one by hand.
train-fig9: deps world-release ## One Fig. 9 run by hand: ALGO=dqn|ddqn|d3qn, SEED=1..3 (recipe fig9-d200: HST setting, 500k env steps, scenario v2)
	$(PY) -m uavjam_rl.train --recipe fig9-d200 --algo $(ALGO) $(TRAIN_OPTS) $(if $(FIG9_STEPS),--total-steps $(FIG9_STEPS)) \
	  --out training/runs/fig9_$(ALGO)_s$(SEED)

# Quantisation-aware distillation (training/uavjam_rl/qat.py): training/policies/<name>/teacher.pt (the trained float
# policy, kept) -> policy.pt (the committed policy: int8-grid weights) + the "qat" section of provenance.json.
QAT_POLICIES ?= none_v3_long vj_v4 hst_v4 none_d200 vj_d200 hst_d200 none_d100 vj_d100 hst_d100 none_p18_d200 none_p16_d200 hst_p18_d200 hst_p16_d200 \
  none_p18_d100 none_p16_d100 hst_p18_d100 hst_p16_d100 \
  $(DEFENCE_POLICIES) $(notdir $(wildcard training/policies/vd[1-4]_a1 training/policies/ar[0-9]_d))
qat: deps world-release ## int8-grid student policy.pt of committed policy NAME from its teacher.pt (about 3 min)
	@test -f "training/policies/$(NAME)/teacher.pt" || \
	  { echo "make qat: no training/policies/$(NAME)/teacher.pt (NAME=<one of $(QAT_POLICIES)>)"; exit 2; }
	$(PY) -m uavjam_rl.qat --teacher training/policies/$(NAME)/teacher.pt --out training/policies/$(NAME)/policy.pt --no-progress

qat-all: deps world-release ## make qat for every committed policy, two at a time
	@printf '%s\n' $(QAT_POLICIES) | xargs -P 2 -I{} sh -c \
	  '$(PY) -m uavjam_rl.qat --teacher training/policies/{}/teacher.pt --out training/policies/{}/policy.pt \
	   --no-progress > $(BUILD)/qat_{}.log 2>&1 && echo "qat {}: done" || { echo "qat {}: FAILED, see $(BUILD)/qat_{}.log"; exit 255; }'

# Committed policy headers (Q16: int8 weights, int16 activations; nearest rounding on the stored grid of an
# int8-grid student, GPTQ otherwise) and the Q8 test fixture. The other committed policies (Table V) are
# exported to $(BUILD)/export for their agreement figures only.
# The v1 headers (none/vj/hst_d100) and the Q8 fixture tests/data/test_q8.h (from none_d100) are kept byte for byte:
# the committed LCM log, golden vectors and M4 checks rest on them. Exported again today their calibration differs
# (the world's rollouts moved in rare steps since: a commanded speed no longer exceeds vmax by one float ulp), so
# make export leaves them alone unless EXPORT_V1=1.
# The defences against the intelligent jammer (vd1..vd4, where committed): int8-grid students (make qat NAME=vd<K>).
DEFENCE_POLICIES ?= $(notdir $(wildcard training/policies/vd[1-4]))
# The arms race's defences a next round's jammer flies against (mk/arms_race.mk) have headers too: ARMS_RACE_HEADERS.
ARMS_RACE_HEADERS ?= ar1_d
# The Table V policies have headers so that make paper-power can fly Table V through the C path (PARTS=table5c).
POWER_HEADERS ?= none_p18_d200 none_p16_d200 hst_p18_d200 hst_p16_d200
EXPORT_POLICIES ?= none_v3_long vj_v4 hst_v4 none_d200 vj_d200 hst_d200 $(DEFENCE_POLICIES) $(ARMS_RACE_HEADERS) $(POWER_HEADERS) \
  $(if $(EXPORT_V1),none_d100 vj_d100 hst_d100)
AGREEMENT_POLICIES ?= $(if $(EXPORT_V1),none_p18_d100 none_p16_d100 hst_p18_d100 hst_p16_d100)
export: deps all world-release ## Regenerate every committed policy header, golden vectors and results/export/<name>.json (agreement on 100k states)
	@for n in $(EXPORT_POLICIES); do \
	  g=""; [ $$n = none_d100 ] && g="--golden tests/data/golden_none_d100.h"; \
	  echo "== export $$n"; \
	  $(PY) -m uavjam_rl.export --policy training/policies/$$n/policy.pt --name $$n --in-bits 16 $$g \
	    --agreement 100000 --agreement-json results/export/$$n.json || exit 1; done
	@for n in $(AGREEMENT_POLICIES); do \
	  echo "== export $$n (agreement only)"; \
	  $(PY) -m uavjam_rl.export --policy training/policies/$$n/policy.pt --name $$n --in-bits 16 \
	    --out $(BUILD)/export/$$n.h --agreement 100000 --agreement-json results/export/$$n.json || exit 1; done
	$(if $(EXPORT_V1),$(PY) -m uavjam_rl.export --policy training/policies/none_d100/policy.pt --name test_q8 --in-bits 8 \
	  --out tests/data/test_q8.h --golden tests/data/golden_test_q8.h)
	@$(MAKE) --no-print-directory blobs

POLICY ?= training/policies/none_d100/policy.pt
NAME ?= custom
BITS ?= 16
export-one: deps all world-release ## One header libuavjam/policies/$(NAME).h from POLICY (BITS=16|8)
	$(PY) -m uavjam_rl.export --policy $(POLICY) --name $(NAME) --in-bits $(BITS) --agreement 100000 \
	  --agreement-json results/export/$(NAME).json

##@ Install (mk/install.mk: install, uninstall)

clean: ## Remove build/ (keeps the venv)
	rm -rf $(BUILD)

help: ## Show this help
	@awk 'BEGIN {FS = ":.*##"} /^##@/ {printf "\n%s\n", substr($$0, 5)} /^[a-zA-Z0-9_-]+:.*##/ {printf "  %-14s %s\n", $$1, $$2}' $(MAKEFILE_LIST)

# Sub-makefiles (LCM, policies, ...): each adds its targets and appends to the variables above.
# mk/lcm.mk first: others (fuzz.mk) name its generated sources in their prerequisites, which make expands
# as it reads them.
include mk/lcm.mk
include $(filter-out mk/lcm.mk,$(sort $(wildcard mk/*.mk)))
