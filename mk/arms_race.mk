# Beyond the paper: the arms race between the intelligent jammer and the defence (alternate training rounds).
# Included by the top-level Makefile: uses its PY, SEED and TRAIN_OPTS.
#
#   make arms-race-jammer DEF=vd2 R=1     round R's jammer: a new jammer (recipe jammer, 1e-3/3 W) trained against
#                                        the committed defence DEF (its header flies the typical UAV in the world),
#                                        the UAV's and the jammer's deadline both DEF's own (300 s for vd2), into
#                                        training/runs/ar<R>_j_s<SEED>, exported to a blob there
#   make arms-race-defence DEF=vd2 R=1    round R's defence: DEF retrained against that jammer (recipe ijdef, warm
#                                        start from DEF's teacher.pt) into training/runs/ar<R>_d_s<SEED>
# Promote them (python -m tools.promote --run training/runs/ar<R>_j_s1 --name ar<R>_j --jammer --made-by "make
# arms-race-jammer DEF=... R=<R>", and without --jammer for the defence; then make qat NAME=ar<R>_d) to
# training/policies/ar<R>_j and ar<R>_d; make paper-intelligent then evaluates the round (table a of
# tools/paper/intelligent.py). A next round needs the new defence's header (make export-one POLICY=... NAME=ar<R>_d,
# and the name in the Makefile's ARMS_RACE_HEADERS so that make export keeps it) so that the next jammer can fly
# against it: round 2 was made by make arms-race-jammer DEF=ar1_d R=2, then make arms-race-defence DEF=ar1_d R=2.

.PHONY: arms-race-jammer arms-race-defence

R ?= 1
DEF ?= vd2
AR_POWER ?= 3.3333333333333335e-4
AR_DEADLINE = $(shell $(PY) -c "import json,sys; print(json.load(open('training/policies/$(DEF)/provenance.json'))['world_config']['deadline_s'])" 2>/dev/null)
AR_JAMMER_RUN = training/runs/ar$(R)_j_s$(SEED)

arms-race-jammer: deps world-release ## Arms race round R: a new jammer against the committed defence DEF (default vd2) into training/runs/ar$(R)_j_s$(SEED)
	@test -f libuavjam/policies/$(DEF).h || { echo "arms-race-jammer: DEF=$(DEF) has no header libuavjam/policies/$(DEF).h (make export-one POLICY=training/policies/$(DEF)/policy.pt NAME=$(DEF))" >&2; exit 2; }
	@test -n "$(AR_DEADLINE)" || { echo "arms-race-jammer: no deadline in training/policies/$(DEF)/provenance.json" >&2; exit 2; }
	$(PY) -m uavjam_rl.train_jammer --recipe jammer --uav-policy $(DEF) --power $(AR_POWER) --deadline $(AR_DEADLINE) \
	  --jammer-deadline $(AR_DEADLINE) $(TRAIN_OPTS) --out $(AR_JAMMER_RUN)
	$(PY) -m uavjam_rl.export --policy $(AR_JAMMER_RUN)/policy_best.pt --name ar$(R)_j --out $(AR_JAMMER_RUN)/ar$(R)_j.h \
	  --blob $(AR_JAMMER_RUN)/ar$(R)_j.ujpb

arms-race-defence: deps all world-release ## Arms race round R: the defence DEF retrained against round R's jammer into training/runs/ar$(R)_d_s$(SEED)
	@test -f $(AR_JAMMER_RUN)/ar$(R)_j.ujpb || { echo "arms-race-defence: no jammer blob $(AR_JAMMER_RUN)/ar$(R)_j.ujpb (make arms-race-jammer DEF=$(DEF) R=$(R))" >&2; exit 2; }
	$(PY) -m uavjam_rl.train --recipe ijdef --uav-jammer $(AR_JAMMER_RUN)/ar$(R)_j.ujpb --init-from training/policies/$(DEF)/teacher.pt \
	  --demo '' --deadline $(AR_DEADLINE) $(TRAIN_OPTS) --out training/runs/ar$(R)_d_s$(SEED)
