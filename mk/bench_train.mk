# make bench-train: wall time on this machine until a D3QN training first reaches SR >= 98% and
# DR >= 98% in a greedy validation of 1000 episodes with no jammer (tools/bench/train.py). Two runs
# side by side, one core each: today's learner (recipe ground) and the learner of the v1 policies
# (recipe ground-d100's settings) on the same scenario. Included by the top-level Makefile.
#
#   make bench-train                       both runs, cap 30 min each; results/bench_train.{md,json,png}
#   make bench-train BENCH_TRAIN_RUNS=new BENCH_TRAIN_CAP_S=900   one run, 15 min cap
#   make bench-train BENCH_TRAIN_OUT=/tmp/bt BENCH_TRAIN_EXTRA='--total-steps 4096 --n-envs 16'  a smoke run

BENCH_TRAIN_RUNS ?= new,old
BENCH_TRAIN_CAP_S ?= 1800
BENCH_TRAIN_OUT ?= results
BENCH_TRAIN_EXTRA ?=

.PHONY: bench-train

bench-train: deps world-release ## Wall time until a training first reaches SR, DR >= 98% (no jammer), new vs old learner: results/bench_train.{md,json,png}
	@mkdir -p $(BUILD)/bench $(BENCH_TRAIN_OUT)
	@bash tools/bench/machine.sh "make bench-train" > $(BUILD)/bench/train_machine.txt
	UAVJAM_WORLD_LIB=$${UAVJAM_WORLD_LIB:-$(abspath $(BUILD))/release/libujworld.so} $(PY) -m tools.bench.train \
	  --runs $(BENCH_TRAIN_RUNS) --cap-s $(BENCH_TRAIN_CAP_S) --out $(BUILD)/bench/train \
	  --header $(BUILD)/bench/train_machine.txt --md $(BENCH_TRAIN_OUT)/bench_train.md \
	  --png $(BENCH_TRAIN_OUT)/bench_train.png $(if $(BENCH_TRAIN_EXTRA),--extra '$(BENCH_TRAIN_EXTRA)')
