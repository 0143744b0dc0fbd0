# The typical UAV's defence against the intelligent UAV jammers (pi^Vd_1..4, paper Sections V and VI-C;
# python -m uavjam_rl.train --help, recipe ijdef). Included by the top-level Makefile: uses its PY, SEED and
# TRAIN_OPTS (SEED=n, TRAIN_WALL_S=s).
#
#   make train-defence J=1 SEED=1                pi^Vd_J against the frozen jammer J (assumption-2: the jammer is
#                                               sensed within 25 m, libuavjam's velocity filter estimates it outside)
#   make train-defence J=1 SEED=1 ASSUMPTION=1   the same with the jammer sensed everywhere (assumption-1)
#   make train-defence J=2 SEED=1 WARM=1         warm start from the attacked policy's teacher.pt (its base-layout
#                                               weights, zero weights on the jammer block), no demonstrations
#   make train-defence J=2 SEED=1 WARM=1 ALGO=dqn   the same learner rule as DQN or DDQN (ALGO=dqn|ddqn; default
#                                               d3qn): the warm start's dueling head becomes the plain head of the
#                                               same Q-function; the convergence comparison of the defence
#   make train-defence J=1 SEED=1 WARM=1 STEPS=1600000   another budget (default the recipe's 800k env steps;
#                                               out dir vd<J>_w_n<STEPS>_s<SEED>)
#   make train-defence J=3 SEED=1 WARM=1 PURSUER=4   the scripted pursuer flies every 4th training and validation
#                                               slot instead of J (out dir ..._p4_s<SEED>): not tuned to J alone
#   make train-defence J=2 SEED=1 INIT=ar2_d     warm start from another committed policy's teacher.pt (here the
#                                               arms race's round-2 defence), no demonstrations (out dir
#                                               vd<J>_i<INIT>_s<SEED>); INIT overrides WARM
# into training/runs/vd<J>_s<SEED> (ASSUMPTION=1: training/runs/vd<J>_a1_s<SEED>; WARM=1: vd<J>_w..._s<SEED>;
# ALGO=dqn: vd<J>_w_dqn_s<SEED>).
#
# The jammer is the committed policy training/policies/j<J>/ by default (JAMMER_DIR=training/runs/j<J>_s<n> for a
# jammer of make train-jammer J=<J> SEED=<n>), flown as a policy BLOB, not as a compiled header: a blob loads into
# the world at run time, so no rebuild of libujworld.so is needed, and it sits beside the jammer's provenance.json,
# from which the trainer reads the jammer's power and deadline. In a run folder the blob j<J>.ujpb (and its header
# j<J>.h) is exported from its policy_best.pt when it is missing or older (uavjam_rl.export --blob: calibrated on
# the jammer's own training world); a committed jammer folder carries its blob already. The typical UAV's deadline is loosened to the jammer's own
# (150 s for J1/J3, 300 s for J2/J4; see --deadline in python -m uavjam_rl.train --help).

.PHONY: train-defence

ASSUMPTION ?= 2
JAMMER_DIR ?= training/policies/j$(J)
DEFENCE_JAMMER_RUN = $(JAMMER_DIR)
DEFENCE_BLOB = $(DEFENCE_JAMMER_RUN)/j$(J).ujpb
DEFENCE_ALGO = $(if $(filter-out d3qn,$(ALGO)),$(ALGO))
DEFENCE_OUT = training/runs/vd$(J)$(if $(INIT),_i$(INIT),$(if $(filter 1,$(WARM)),_w))$(if $(filter 1,$(ASSUMPTION)),_a1)$(if $(DEFENCE_ALGO),_$(DEFENCE_ALGO))$(if $(STEPS),_n$(STEPS))$(if $(PURSUER),_p$(PURSUER))_s$(SEED)
DEFENCE_WARM = $(if $(INIT),--init-from training/policies/$(INIT)/teacher.pt --demo '',$(if $(filter 1,$(WARM)),--init-from training/policies/$(JAMMER_UAV_$(J))/teacher.pt --demo ''))

train-defence: deps all world-release ## Train the defence pi^Vd against the jammer J=1|2|3|4 (training/policies/j$(J), or JAMMER_DIR=<run>; recipe ijdef; ASSUMPTION=1|2; WARM=1) into training/runs/vd$(J)_s$(SEED)
	@case "$(J)" in 1|2|3|4) ;; *) echo "train-defence: J must be 1, 2, 3 or 4 (got '$(J)'): the jammer J<J> of make train-jammer" >&2; exit 2;; esac
	@case "$(ASSUMPTION)" in 1|2) ;; *) echo "train-defence: ASSUMPTION must be 1 (jammer always sensed) or 2 (sensed within the sensing radius, estimated outside; default), got '$(ASSUMPTION)'" >&2; exit 2;; esac
	@test -f $(DEFENCE_BLOB) || test -f $(DEFENCE_JAMMER_RUN)/policy_best.pt || { echo "train-defence: the jammer J$(J) is missing: neither $(DEFENCE_BLOB) nor $(DEFENCE_JAMMER_RUN)/policy_best.pt exists; train it first (make train-jammer J=$(J) SEED=1, then JAMMER_DIR=training/runs/j$(J)_s1)" >&2; exit 2; }
	@test -f $(DEFENCE_JAMMER_RUN)/provenance.json || { echo "train-defence: $(DEFENCE_JAMMER_RUN)/provenance.json is missing: the jammer's power and deadline come from it" >&2; exit 2; }
	@if [ -f $(DEFENCE_JAMMER_RUN)/policy_best.pt ] && { [ ! -f $(DEFENCE_BLOB) ] || [ $(DEFENCE_JAMMER_RUN)/policy_best.pt -nt $(DEFENCE_BLOB) ]; }; then \
	  echo "$(PY) -m uavjam_rl.export --policy $(DEFENCE_JAMMER_RUN)/policy_best.pt --name j$(J) --out $(DEFENCE_JAMMER_RUN)/j$(J).h --blob $(DEFENCE_BLOB)"; \
	  $(PY) -m uavjam_rl.export --policy $(DEFENCE_JAMMER_RUN)/policy_best.pt --name j$(J) --out $(DEFENCE_JAMMER_RUN)/j$(J).h --blob $(DEFENCE_BLOB) || exit 1; \
	fi
	@test -z "$(INIT)" || test -f training/policies/$(INIT)/teacher.pt || { echo "train-defence: INIT=$(INIT) has no training/policies/$(INIT)/teacher.pt" >&2; exit 2; }
	@case "$(or $(ALGO),d3qn)" in d3qn|ddqn|dqn) ;; *) echo "train-defence: ALGO must be d3qn, ddqn or dqn (got '$(ALGO)')" >&2; exit 2;; esac
	$(PY) -m uavjam_rl.train --recipe ijdef --uav-jammer $(DEFENCE_BLOB) $(if $(filter 1,$(ASSUMPTION)),--jammer-always-sensed) $(DEFENCE_WARM) $(if $(DEFENCE_ALGO),--algo $(DEFENCE_ALGO)) $(if $(STEPS),--total-steps $(STEPS)) $(if $(PURSUER),--pursuer-every $(PURSUER)) $(TRAIN_OPTS) --out $(DEFENCE_OUT)
