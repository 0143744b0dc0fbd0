# Policy blobs (libuavjam/include/uavjam/blob.h): libuavjam/policies/<name>.ujpb beside each
# committed header, written by tools/build/write_blob.c from the compiled header (make export
# runs make blobs after regenerating the headers; tests/c/test_blob.c checks they are current).
.PHONY: blobs
POLICY_NAMES := $(patsubst libuavjam/policies/%.h,%,$(POLICY_HDRS))
BLOBS := $(patsubst %,libuavjam/policies/%.ujpb,$(POLICY_NAMES))

$(BUILD)/release/write_blob: tools/build/write_blob.c $(BUILD)/release/libujpolicies.a $(BUILD)/release/libuavjam.a
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror $(INC) -Ilibuavjam/policies $< $(BUILD)/release/libujpolicies.a $(BUILD)/release/libuavjam.a -o $@

blobs: $(BUILD)/release/write_blob ## Write libuavjam/policies/<name>.ujpb (loadable policy blob) for every committed header
	@for n in $(POLICY_NAMES); do $(BUILD)/release/write_blob $$n libuavjam/policies/$$n.ujpb || exit 1; done

# The blob test reads the committed blobs and includes the headers.
$(foreach v,release asan v3,$(BUILD)/$(v)/tests/test_blob): $(POLICY_HDRS) $(BLOBS)
$(foreach v,release asan v3,$(BUILD)/$(v)/tests/test_contract): libuavjam/policies/none_d100.h
