# The oracle's bound: the full-knowledge planner (firmware_sim/world/oracle.*,
# uj_world_oracle_actions) in both modes beside the scripted pilot, per jammer setting, at 100, 150
# and 200 s. Included at the end of the top-level Makefile: uses its PY and BUILD.
#
#   make oracle-bound                  1000 episodes per row of seed 900000 (no table uses it) into
#                                      results/oracle_bound.md and .json (about 6 min on one core)
#   make oracle-bound EPISODES=100 OUT=/tmp/ob   a trial run elsewhere

.PHONY: oracle-bound

oracle-bound: deps world-release ## Oracle planner bound beside the scripted pilot: all settings at 100/150/200 s into results/oracle_bound.{md,json} (EPISODES=1000 OUT=results/oracle_bound)
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m uavjam_rl.oracle --episodes $(or $(EPISODES),1000) --seed 900000 $(if $(OUT),--out $(OUT))
