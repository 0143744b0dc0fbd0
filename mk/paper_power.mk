# Paper Table V (node and jammer power) and the Fig. 9 counterpart (DQN / DDQN / D3QN).
# Included at the end of the top-level Makefile: uses its PY and BUILD.
#
#   make paper-power               Table V (5000 episodes per row), radii, Fig. 9 and its table from the
#                                  committed policies training/policies/{none,hst}_{p18,p16}_d200 (scenario
#                                  v2; make matrix ONLY=p1, make promote-power, make qat) and the Fig. 9
#                                  trainings of the matrix store results/matrix/train/fig9_* (make matrix
#                                  ONLY=fig9); writes results/power_study.md,
#                                  results/power/*.json, results/fig9_convergence.png and a marked section
#                                  of results/ground_jamming.md
#   make paper-power PARTS=fig9    one part (table5, table5c, radii, fig9); EPISODES=N for fewer episodes
#   make paper-power PARTS=table5c Table V's policies through libuavjam's C fixed-point path (their committed
#                                  headers: make export) beside PyTorch: results/power/table5_<p>_c.json
#   make paper-power OUT=/tmp/x    write there instead of results/ (a small trial run must not
#                                  replace the committed results)

.PHONY: paper-power

paper-power: deps all world-release ## Paper Table V, radii and Fig. 9 (DQN/DDQN/D3QN) from committed policies and logs (PARTS=table5,table5c,radii,fig9 EPISODES=5000 OUT=results)
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(BUILD)/release/libujworld.so} $(PY) -m tools.paper.power --episodes $(or $(EPISODES),5000) $(if $(PARTS),--parts $(PARTS)) $(if $(OUT),--out $(OUT))
