# Install, uninstall, the versioned shared library and the pkg-config files.
#
#   make install PREFIX=/opt/uavjam     headers (uavjam/*.h, uavjam/policies/*.h), libuavjam.a,
#                                       libuavjam.so.MAJOR.MINOR.PATCH (SONAME libuavjam.so.MAJOR)
#                                       with its links, libuavjam_policies.a (the registry of the
#                                       committed policies), the policy blobs in share/uavjam/policies,
#                                       lib/pkgconfig/uavjam.pc and uavjam-policies.pc
#   make uninstall PREFIX=/opt/uavjam   removes exactly those files
#
# uavjam.pc links the shared library with an rpath to PREFIX/lib, so `cc app.c $(pkg-config --cflags
# --libs uavjam)` builds a program that starts without LD_LIBRARY_PATH; `--static` gives the archive.
.PHONY: install uninstall lib-soname

UJ_VERSION := $(shell sed -n 's/^\#define UAVJAM_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$$/\2/p' libuavjam/include/uavjam/config.h | paste -sd.)
UJ_MAJOR := $(firstword $(subst ., ,$(UJ_VERSION)))
UJ_SO := libuavjam.so.$(UJ_VERSION)
UJ_SONAME := libuavjam.so.$(UJ_MAJOR)
LIBDIR ?= $(PREFIX)/lib
INCDIR ?= $(PREFIX)/include
DATADIR ?= $(PREFIX)/share/uavjam
UJ_PUBLIC_HDRS := $(sort $(wildcard libuavjam/include/uavjam/*.h))
UJ_BLOBS := $(sort $(wildcard libuavjam/policies/*.ujpb))

$(BUILD)/release/soname/$(UJ_SO): $(patsubst libuavjam/src/%.c,$(BUILD)/release/obj/%.o,$(LIB_SRCS))
	@mkdir -p $(@D)
	$(CC) -shared -Wl,-soname,$(UJ_SONAME) -o $@ $^

lib-soname: $(BUILD)/release/soname/$(UJ_SO)

install: all lib-soname $(BUILD)/release/libujpolicies.a ## Install headers, policy headers and blobs, libuavjam.a/.so.MAJOR (SONAME), pkg-config files under PREFIX (default /usr/local)
	install -d $(DESTDIR)$(INCDIR)/uavjam/policies $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(DATADIR)/policies
	install -m 644 $(UJ_PUBLIC_HDRS) $(DESTDIR)$(INCDIR)/uavjam/
	install -m 644 $(POLICY_HDRS) libuavjam/policies/registry.h $(DESTDIR)$(INCDIR)/uavjam/policies/
	$(if $(UJ_BLOBS),install -m 644 $(UJ_BLOBS) $(DESTDIR)$(DATADIR)/policies/)
	install -m 644 $(BUILD)/release/libuavjam.a $(DESTDIR)$(LIBDIR)/
	install -m 644 $(BUILD)/release/libujpolicies.a $(DESTDIR)$(LIBDIR)/libuavjam_policies.a
	install -m 755 $(BUILD)/release/soname/$(UJ_SO) $(DESTDIR)$(LIBDIR)/
	ln -sf $(UJ_SO) $(DESTDIR)$(LIBDIR)/$(UJ_SONAME)
	ln -sf $(UJ_SONAME) $(DESTDIR)$(LIBDIR)/libuavjam.so
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCDIR@|$(INCDIR)|' -e 's|@DATADIR@|$(DATADIR)|' \
	  -e 's|@VERSION@|$(UJ_VERSION)|' libuavjam/uavjam.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/uavjam.pc
	sed -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@VERSION@|$(UJ_VERSION)|' libuavjam/uavjam-policies.pc.in \
	  > $(DESTDIR)$(LIBDIR)/pkgconfig/uavjam-policies.pc

uninstall: ## Remove what make install put under PREFIX (same PREFIX and DESTDIR)
	rm -f $(addprefix $(DESTDIR)$(INCDIR)/uavjam/,$(notdir $(UJ_PUBLIC_HDRS)))
	rm -f $(addprefix $(DESTDIR)$(INCDIR)/uavjam/policies/,$(notdir $(POLICY_HDRS)) registry.h)
	rm -f $(addprefix $(DESTDIR)$(DATADIR)/policies/,$(notdir $(UJ_BLOBS)))
	rm -f $(addprefix $(DESTDIR)$(LIBDIR)/,libuavjam.a libuavjam_policies.a $(UJ_SO) $(UJ_SONAME) libuavjam.so)
	rm -f $(DESTDIR)$(LIBDIR)/pkgconfig/uavjam.pc $(DESTDIR)$(LIBDIR)/pkgconfig/uavjam-policies.pc
	-rmdir $(DESTDIR)$(INCDIR)/uavjam/policies $(DESTDIR)$(INCDIR)/uavjam $(DESTDIR)$(DATADIR)/policies $(DESTDIR)$(DATADIR) 2>/dev/null

# make test: install into $(BUILD)/integration/prefix, build the C++17 program, the C example and
# the mismatched-limits callers against the installed tree, run them, uninstall (one TAP script).
UJ_IT_PREFIX := $(abspath $(BUILD))/integration/prefix
.PHONY: integration-test-build
integration-test-build: $(BUILD)/integration/tests/integration
$(BUILD)/integration/tests/integration: tests/integration/run.sh
	@mkdir -p $(@D)
	@printf '#!/usr/bin/env bash\nexec bash %s %s %s "$$@"\n' "$(abspath tests/integration/run.sh)" "$(abspath $(BUILD))" "$(CURDIR)" > $@
	@chmod +x $@
TEST_EXTRA_BUILD += integration-test-build
TEST_EXTRA_BINS += $(BUILD)/integration/tests/integration
