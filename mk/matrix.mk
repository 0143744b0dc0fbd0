# The experiment matrix on Ray (tools/matrix): every policy of the tables over its training seeds and every
# evaluation row, as Ray tasks, resumable. Included at the end of the top-level Makefile: uses its PY and BUILD.
#
#   make matrix                 train and evaluate what results/matrix lacks (tools/matrix/matrix.toml);
#                               local Ray on this machine's cores, or the cluster at $RAY_ADDRESS
#   make matrix DRY=1           the plan only: what is done, what is missing, the core-hours it needs
#   make matrix ONLY=REGEX      only the missing tasks whose key matches (and the trainings they need)
#   make matrix SEEDS=5         every policy with 5 seeds (the file's per-policy numbers otherwise)
#   make matrix-stats           the statistics over seeds of what the store holds: results/matrix/stats.md
#   make matrix-smoke           two smoke trainings and two rows into $(BUILD)/matrix-smoke, then the jammer chain
#                               (a smoke jammer, a defence against it, two rows flying it) into
#                               $(BUILD)/matrix-smoke-jammer (~2 min)

.PHONY: matrix matrix-smoke matrix-stats

MATRIX ?= tools/matrix/matrix.toml
MATRIX_STORE ?= results/matrix
MATRIX_ARGS = --lib $(BUILD)/release/libujworld.so $(if $(DRY),--dry-run --list) $(if $(ONLY),--only '$(ONLY)') \
  $(if $(SEEDS),--seeds $(SEEDS)) $(if $(CPUS),--num-cpus $(CPUS))

# requirements-matrix.txt is installed by the deps rule; a change of it re-runs that rule.
$(VENV)/.deps-stamp: requirements-matrix.txt

matrix: deps world-release ## Train and evaluate what the matrix lacks, on Ray (DRY=1 plan only, ONLY=REGEX, SEEDS=N; RAY_ADDRESS=cluster)
	$(PY) -m tools.matrix.run --matrix $(MATRIX) --store $(MATRIX_STORE) $(MATRIX_ARGS)

matrix-stats: deps ## Statistics over training seeds (spread, IQM, bootstrap 95% CI) of the matrix store: $(MATRIX_STORE)/stats.md
	$(PY) -m tools.matrix.stats --matrix $(MATRIX) --store $(MATRIX_STORE) --out $(MATRIX_STORE)/stats.md \
	  --json $(MATRIX_STORE)/stats.json

matrix-smoke: deps world-release ## The smoke matrices (2 trainings of 1024 env steps, 2 rows per seed; a jammer, its defence, 2 rows flying it) on a local Ray into $(BUILD)/matrix-smoke*
	$(PY) -m tools.matrix.run --matrix tools/matrix/smoke.toml --store $(BUILD)/matrix-smoke --lib $(BUILD)/release/libujworld.so \
	  $(if $(CPUS),--num-cpus $(CPUS))
	$(PY) -m tools.matrix.run --matrix tools/matrix/smoke_jammer.toml --store $(BUILD)/matrix-smoke-jammer \
	  --lib $(BUILD)/release/libujworld.so $(if $(CPUS),--num-cpus $(CPUS))
	$(PY) -m tools.matrix.stats --matrix tools/matrix/smoke.toml --store $(BUILD)/matrix-smoke --reps 2000 \
	  --out $(BUILD)/matrix-smoke/stats.md && cat $(BUILD)/matrix-smoke/stats.md
