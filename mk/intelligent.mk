# Paper Tables VII, VIII and IX: the intelligent UAV jammer and the defence pi^Vd (tools/paper/intelligent.py).
# Included by the top-level Makefile (its mk/*.mk wildcard): uses its PY and BUILD.
#
#   make paper-intelligent               Tables VII (pi^V_1, pi^V_2 without a jammer), VIII (each against the
#                                        jammers trained on it) and IX (pi^Vd_K against J_K; pi^Vd_2, pi^Vd_4
#                                        against J1-J4), 5000 episodes per row, from training/policies/
#                                        {none_d100,none_d200,vd<K>,j<K>}; rows whose policy or jammer is not
#                                        committed are listed as missing. Writes results/intelligent/table{7,8,9}.json
#                                        and results/intelligent_jammer.md (notes: results/intelligent_jammer.notes.md)
#   make paper-intelligent TABLES=9      one table; EPISODES=N for fewer episodes; ENGINE=c flies the policies that
#                                        have a committed header by libuavjam (the others by PyTorch)
#   make paper-intelligent OUT=/tmp/x    write there instead of results/ (a small trial run must not replace the
#                                        committed results)
#   make paper-intelligent ENGINE=c      only the rows whose policy has a committed header, flown by libuavjam's
#                                        fixed-point path: results/intelligent/table<k>_c.json, compared in the report
#                                        (without ENGINE: PyTorch for TABLES, then Table IX through the C path too;
#                                        ENGINE=torch: PyTorch only)
# Then the figures (tools/paper/intelligent_figs.py): the trajectories (no jammer, J2 vs pi^V_2, J2 vs pi^Vd_2),
# Fig. 8 (assumption-1 vs -2 training curves of pi^Vd_2) and Fig. 10 (DQN / DDQN / D3QN training pi^Vd_2), from
# the committed policies and training/logs/defence/ (python -m tools.paper.intelligent_figs --collect RUN copies a
# finished run's logs there), and the report is written again with them.

.PHONY: paper-intelligent

paper-intelligent: deps all world-release ## Paper Tables VII, VIII, IX, the trajectory figure and Figs. 8 and 10 (intelligent UAV jammer, defence pi^Vd) from committed policies and jammers (TABLES=7,8,9 EPISODES=5000 ENGINE=torch|c OUT=results)
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m tools.paper.intelligent --episodes $(or $(EPISODES),5000) $(if $(TABLES),--tables $(TABLES)) $(if $(ENGINE),--engine $(ENGINE)) $(if $(OUT),--out $(OUT))
	$(if $(ENGINE),,$(if $(or $(if $(TABLES),,1),$(findstring 9,$(TABLES))),UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m tools.paper.intelligent --episodes $(or $(EPISODES),5000) --tables 9 --engine c $(if $(OUT),--out $(OUT))))
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m tools.paper.intelligent_figs $(if $(OUT),--out $(OUT))
	$(PY) -m tools.paper.intelligent --report-only $(if $(OUT),--out $(OUT))
