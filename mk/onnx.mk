# ONNX export of the float policies and the Python side of the decision benchmark.
# Included at the end of the top-level Makefile: uses its PY and BUILD.
#
#   make onnx            every committed training/policies/<name>/policy.pt -> $(BUILD)/onnx/<name>.onnx,
#                        each checked against PyTorch with onnxruntime on 4000 rollout states
#   make bench-policy    PyTorch and onnxruntime ns per decision at batch 1, one thread
#                        (tools/bench/policy.py) for the committed none_d100 policy;
#                        C_JSON=file adds the C int/float figures of tools/bench/step.c

ONNX_POLICIES := $(sort $(wildcard training/policies/*/policy.pt))
BENCH_POLICY ?= training/policies/none_d100/policy.pt
BENCH_POLICY_STATES ?= 2000
BENCH_POLICY_JSON ?= $(BUILD)/bench/policy.json
C_JSON ?=

.PHONY: onnx bench-policy

onnx: deps world-release ## ONNX export of each committed policy to $(BUILD)/onnx/<name>.onnx, checked with onnxruntime
	@set -e; for p in $(ONNX_POLICIES); do \
	  n=$$(basename $$(dirname $$p)); \
	  echo "== $$p -> $(BUILD)/onnx/$$n.onnx"; \
	  $(PY) -m uavjam_rl.onnx_export --policy $$p --out $(BUILD)/onnx/$$n.onnx; \
	done

bench-policy: deps world-release ## PyTorch and onnxruntime ns per decision (batch 1, one thread; C_JSON=file adds the C paths)
	$(PY) -m tools.bench.policy --policy $(BENCH_POLICY) --states $(BENCH_POLICY_STATES) \
	  --json $(BENCH_POLICY_JSON) $(if $(C_JSON),--c-json $(C_JSON))
