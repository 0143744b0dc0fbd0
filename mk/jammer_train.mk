# The intelligent UAV jammers of the paper's Section VI-C (python -m uavjam_rl.train_jammer --help).
# Included by the top-level Makefile: uses its PY, SEED and TRAIN_OPTS (SEED=n, TRAIN_WALL_S=s).
#
#   make train-jammer J=1 SEED=1   J1: against pi^V_1 (none_d100, deadline 100 s, jammer 150 s) at 1e-3/3 W
#                         J=2      J2: against pi^V_2 (none_d200, deadline 200 s, jammer 300 s) at 1e-3/3 W
#                         J=3, 4   J3, J4: as J1, J2 at 1e-4 W
# into training/runs/j<J>_s<SEED> (recipe jammer). The deadlines follow the frozen policy's provenance.
# A jammer needs its typical UAV's committed header libuavjam/policies/<name>.h (none_d200 may not be
# committed yet: the target then stops and says so).

.PHONY: train-jammer

JAMMER_UAV_1 := none_d100
JAMMER_UAV_2 := none_d200
JAMMER_UAV_3 := none_d100
JAMMER_UAV_4 := none_d200
JAMMER_POWER_1 := 3.3333333333333335e-4
JAMMER_POWER_2 := 3.3333333333333335e-4
JAMMER_POWER_3 := 1e-4
JAMMER_POWER_4 := 1e-4

train-jammer: deps world-release ## Train the intelligent UAV jammer J=1|2|3|4 (D3QN (256, 128), recipe jammer; against none_d100 / none_d200 at 1e-3/3 W or 1e-4 W) into training/runs/j$(J)_s$(SEED)
	@case "$(J)" in 1|2|3|4) ;; *) echo "train-jammer: J must be 1, 2, 3 or 4 (got '$(J)'): J1/J2 attack none_d100/none_d200 at 1e-3/3 W, J3/J4 at 1e-4 W" >&2; exit 2;; esac
	@test -f libuavjam/policies/$(JAMMER_UAV_$(J)).h || { echo "train-jammer: J$(J) attacks $(JAMMER_UAV_$(J)), but libuavjam/policies/$(JAMMER_UAV_$(J)).h is missing: commit that policy (training/policies/$(JAMMER_UAV_$(J))/, make qat NAME=$(JAMMER_UAV_$(J)), make export) first" >&2; exit 2; }
	$(PY) -m uavjam_rl.train_jammer --recipe jammer --uav-policy $(JAMMER_UAV_$(J)) --power $(JAMMER_POWER_$(J)) $(TRAIN_OPTS) --out training/runs/j$(J)_s$(SEED)
