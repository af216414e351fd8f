# SPDX-License-Identifier: MIT
# glovepup - GNU make build.  `make` builds ./glovepup, `make check` runs every test.
#
# Sources are found by wildcard, so a new file under src/<dir>/ or tests/<dir>/ needs no
# edit here.  Layers, each a static library linked in this order by the program:
#   src/core   libcore.a  pure C17 + cglm + inih; what the unit tests link (its rooms
#                         model, step, format and base are one library)
#   src/input  libinput.a glove sources (P5 through hidapi-libusb, trace, virtual, VMC,
#                         gamepad through libevdev)
#   src/output liboutput.a headless JSON, BVH export, OSC/VMC through liblo
#   src/tui    libtui.a   the only layer that includes curses
#   src/cmd    libcmd.a   one file per subcommand; src/main.c dispatches to them
#
# Built-in data: tools/bake.c (linked with libcore) fits the character, key postures and
# clips of data/ as a start from those files would and writes them as C into
# $(B)/gen/baked.c (core/bake.h), compiled into the program, so a start parses no BVH.
# It is made again whenever libcore or a file under data/ changes; nothing of it is
# committed.
#
# Flavours: the default build goes to build/rel; SANITIZE=1 builds with ASan+UBSan into
# build/san; `make check` builds with -Werror into build/rel-w or build/san-w.  A flags stamp per flavour rebuilds objects whenever the flags change, so
# `make check` (which adds -Werror) never reuses objects built without it.

VERSION    = 0.1.0

PREFIX     ?= /usr/local
BINDIR     ?= $(PREFIX)/bin
DATADIR    ?= $(PREFIX)/share
MANDIR     ?= $(DATADIR)/man
PKGDATADIR  = $(DATADIR)/glovepup
BASHCOMPDIR ?= $(DATADIR)/bash-completion/completions
ZSHCOMPDIR ?= $(DATADIR)/zsh/site-functions

CC         ?= cc
CLANG      ?= clang
PKG_CONFIG ?= pkg-config

# udev reads rules only from /etc, /run and /usr/lib (or /lib) udev/rules.d, never from
# under a PREFIX such as /usr/local, so the rule's directory does not follow PREFIX: it is
# udev's own (udev.pc's udevdir) when installed, else /usr/lib/udev/rules.d for a system
# install (PREFIX=/usr) and /etc/udev/rules.d, the administrator's, for a local one.
# Recursive, so that only install and uninstall ask pkg-config.
UDEV_PC     = $(shell $(PKG_CONFIG) --variable=udevdir udev 2>/dev/null)
UDEVDIR    ?= $(if $(UDEV_PC),$(UDEV_PC)/rules.d,$(if $(filter /usr /usr/,$(PREFIX)),/usr/lib/udev/rules.d,/etc/udev/rules.d))
UDEV_RULE   = 70-glovepup-p5.rules
INSTALL    ?= install
CFLAGS     ?= -O2 -g
LDFLAGS    ?=

# pkg-config modules per layer; scripts/deps maps them to Debian packages.
PKGS_CORE  = cglm inih
PKGS_INPUT = hidapi-libusb libevdev
PKGS_TUI   = ncursesw
PKGS_OUT   = liblo
PKGS_TEST  = cmocka
PKGS_USB   = umockdev-1.0
PKGS_ALL   = $(PKGS_CORE) $(PKGS_INPUT) $(PKGS_TUI) $(PKGS_OUT) $(PKGS_TEST)

# Goals that need the libraries or the test tools.  When scripts/deps --check finds
# something missing, these goals first run scripts/deps (which installs it, or names the
# packages) and then re-run make once; a second miss goes on to the build, whose own
# errors then say what is wrong.
BUILD_GOALS = all check demo docs bench fuzz install motions long-trace glovepup \
              motion-report interop
ifneq ($(GP_DEPS_TRIED),1)
DEPS_OK := $(shell sh scripts/deps --check >/dev/null 2>&1 && echo yes)
else
DEPS_OK := yes
endif

ifneq ($(DEPS_OK),yes)

.PHONY: $(BUILD_GOALS)
$(BUILD_GOALS):
	@sh scripts/deps
	@$(MAKE) --no-print-directory GP_DEPS_TRIED=1 $@

else

ifeq ($(SANITIZE),1)
FLAVOUR    = san
SAN_FLAGS  = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
else
FLAVOUR    = rel
SAN_FLAGS  =
endif
B          = build/$(FLAVOUR)$(if $(filter 1,$(WERROR)),-w)

# Flags the build needs, kept out of the user's CFLAGS (GNU coding standards).
# -ffp-contract=off: headless output must be byte-identical across machines, and fused
# multiply-adds would change the last bits of floats on some targets.
WARN       = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
             -Wwrite-strings -Wundef -Wpointer-arith -Wformat=2
ifeq ($(WERROR),1)
WARN      += -Werror
endif
GP_CPPFLAGS = -D_POSIX_C_SOURCE=200809L -DGLOVEPUP_VERSION='"$(VERSION)"' \
              -DGLOVEPUP_DATADIR='"$(PKGDATADIR)"' -Isrc
GP_CFLAGS   = -std=c17 $(WARN) -ffp-contract=off -MMD -MP $(SAN_FLAGS)

pc_cflags  = $(shell $(PKG_CONFIG) --cflags $(1))
pc_libs    = $(shell $(PKG_CONFIG) --libs $(1))

CFLAGS_CORE  = $(call pc_cflags,$(PKGS_CORE))
CFLAGS_INPUT = $(call pc_cflags,$(PKGS_INPUT))
CFLAGS_TUI   = $(call pc_cflags,$(PKGS_TUI))
CFLAGS_OUT   = $(call pc_cflags,$(PKGS_OUT))
CFLAGS_TEST  = $(call pc_cflags,$(PKGS_TEST))
LIBS_PROG    = $(call pc_libs,$(PKGS_CORE) $(PKGS_INPUT) $(PKGS_TUI) $(PKGS_OUT)) -lm
LIBS_TEST    = $(call pc_libs,$(PKGS_TEST))

ALL_CFLAGS   = $(GP_CPPFLAGS) $(CPPFLAGS) $(GP_CFLAGS) $(CFLAGS)

LAYERS       = core input output tui cmd
src_of       = $(sort $(wildcard src/$(1)/*.c src/$(1)/*/*.c))
obj_of       = $(patsubst src/%.c,$(B)/%.o,$(call src_of,$(1)))
# gen/baked.o sits after libcmd and libtui, which refer to it, and before libcore
BAKED        = $(B)/gen/baked.o
LIBS_A       = $(B)/libcmd.a $(B)/libtui.a $(BAKED) $(B)/liboutput.a $(B)/libinput.a $(B)/libcore.a
BAKE_INPUTS  = data/character.bvh $(sort $(wildcard data/postures/*.bvh data/motions/*.bvh))

CORE_TESTS   = $(patsubst tests/%.c,$(B)/tests/%,$(sort $(wildcard tests/core/test_*.c)))
INPUT_TESTS  = $(patsubst tests/%.c,$(B)/tests/%,$(sort $(wildcard tests/input/test_*.c)))
OUT_TESTS    = $(patsubst tests/%.c,$(B)/tests/%,$(sort $(wildcard tests/output/test_*.c)))
TUI_TESTS    = $(patsubst tests/%.c,$(B)/tests/%,$(sort $(wildcard tests/tui/test_*.c)))
CMD_TESTS    = $(patsubst tests/%.c,$(B)/tests/%,$(sort $(wildcard tests/cmd/test_*.c)))
UNIT_TESTS   = $(CORE_TESTS) $(INPUT_TESTS) $(OUT_TESTS) $(TUI_TESTS) $(CMD_TESTS)
USB_EMU      = $(patsubst tests/usb/%.c,$(B)/tests/usb/%,$(sort $(wildcard tests/usb/*.c)))
TOOLS        = $(patsubst tools/%.c,$(B)/tools/%,$(sort $(filter-out tools/motion_quality.c,$(wildcard tools/*.c))))
BENCHES      = $(patsubst tests/bench/%.c,$(B)/bench/%,$(sort $(wildcard tests/bench/*.c)))
FUZZERS      = $(patsubst tests/fuzz/%.c,build/fuzz/%,$(sort $(wildcard tests/fuzz/fuzz_*.c)))
MANPAGES     = $(sort $(wildcard man/*.[1-9]))

.PHONY: all check demo docs bench fuzz install install-udev uninstall uninstall-udev clean motions long-trace lint-man flags \
        motion-report deb interop
all: glovepup

# --- flags stamp -------------------------------------------------------------------
FLAGS_LINE = $(CC) $(ALL_CFLAGS) $(LDFLAGS)
$(B)/.flags: flags
	@mkdir -p $(B)
	@echo '$(FLAGS_LINE)' | cmp -s - $@ || echo '$(FLAGS_LINE)' > $@

# --- objects -------------------------------------------------------------------------
$(B)/core/%.o: src/core/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) -c $< -o $@
$(B)/input/%.o: src/input/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) $(CFLAGS_INPUT) -c $< -o $@
$(B)/output/%.o: src/output/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) $(CFLAGS_OUT) -c $< -o $@
$(B)/tui/%.o: src/tui/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) $(CFLAGS_TUI) -c $< -o $@
$(B)/cmd/%.o: src/cmd/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) $(CFLAGS_INPUT) $(CFLAGS_OUT) $(CFLAGS_TUI) -c $< -o $@
$(B)/main.o: src/main.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) -c $< -o $@

define layer_lib
$(B)/lib$(1).a: $(call obj_of,$(1))
	@mkdir -p $$(@D)
	rm -f $$@
	$$(AR) rcs $$@ $$^
endef
$(foreach l,$(LAYERS),$(eval $(call layer_lib,$(l))))

# The built-in data (see the top); written to a temporary name and renamed, so that a
# failed run never leaves a half file that make would take as made.
$(B)/gen/baked.c: $(B)/tools/bake $(BAKE_INPUTS)
	@mkdir -p $(@D)
	$(B)/tools/bake data $@.tmp && mv -f $@.tmp $@
# -O0 -g0: a table of constants gains nothing from the optimiser or debug information,
# and compiles in a fraction of the time
$(BAKED): $(B)/gen/baked.c $(B)/.flags
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) -O0 -g0 -c $< -o $@

$(B)/glovepup: $(B)/main.o $(LIBS_A)
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $(B)/main.o $(LIBS_A) $(LIBS_PROG)

# The program lives at ./glovepup; a sanitizer build leaves it in build/san.  Copied then
# renamed, so that a glovepup still running (a demo in another terminal) neither stops
# the build ("text file busy") nor sees its file change under it.
glovepup: $(B)/glovepup
ifeq ($(FLAVOUR),rel)
	cp $(B)/glovepup $@.tmp && mv -f $@.tmp $@
endif

# --- tests -----------------------------------------------------------------------------
# tests/<layer>/test_x.c links the layers up to its own (core tests link libcore alone).
# The motion-quality metrics live beside the motion report (tools/); two tests use them.
$(B)/tests/core/test_motion_quality $(B)/tests/core/test_body: $(B)/tools/motion_quality.o
$(B)/tests/%.o: tests/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -Itests -Itools $(CFLAGS_CORE) $(CFLAGS_INPUT) $(CFLAGS_OUT) $(CFLAGS_TUI) $(CFLAGS_TEST) -c $< -o $@
$(CORE_TESTS): $(B)/tests/%: $(B)/tests/%.o $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $(filter %.o,$^) $(filter %.a,$^) $(LIBS_TEST) $(call pc_libs,$(PKGS_CORE)) -lm
# the BVH reader before issue 25, the reference the fast one is held to
$(B)/tests/core/test_bvh: $(B)/tests/core/bvh_ref.o
# test_bvh again against bvh.c's plain-C paths (-DBVH_NO_SIMD: what a machine without SSE2
# runs), linked ahead of libcore.a so that they replace its bvh.o
BVH_PLAIN = $(B)/tests/core/test_bvh_plain
$(B)/tests/core/bvh_plain.o: src/core/format/bvh.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) -DBVH_NO_SIMD -c $< -o $@
$(BVH_PLAIN): $(B)/tests/core/test_bvh.o $(B)/tests/core/bvh_ref.o $(B)/tests/core/bvh_plain.o \
              $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_TEST) $(call pc_libs,$(PKGS_CORE)) -lm
check-build: $(BVH_PLAIN)
# input tests link liblo too: the VMC source's tests write their datagrams with it
# test_bake compares the built-in data with data/ parsed
$(B)/tests/core/test_bake: $(BAKED)
$(INPUT_TESTS): $(B)/tests/%: $(B)/tests/%.o $(B)/libinput.a $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_TEST) $(call pc_libs,$(PKGS_CORE) $(PKGS_INPUT) $(PKGS_OUT)) -lm
$(OUT_TESTS): $(B)/tests/%: $(B)/tests/%.o $(B)/liboutput.a $(B)/libinput.a $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_TEST) $(call pc_libs,$(PKGS_CORE) $(PKGS_INPUT) $(PKGS_OUT)) -lm
$(TUI_TESTS): $(B)/tests/%: $(B)/tests/%.o $(B)/libtui.a $(BAKED) $(B)/liboutput.a $(B)/libinput.a $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_TEST) $(LIBS_PROG)
$(CMD_TESTS): $(B)/tests/%: $(B)/tests/%.o $(LIBS_A)
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_TEST) $(LIBS_PROG)

# tests/usb/p5emu: the emulated P5 tower; tests/usb/padplug: the emulated gamepad unplugged
# and replugged (both umockdev, every tests/usb/*.c).  Never sanitized: they run under the
# umockdev preload library, which ASan refuses to follow.
$(USB_EMU): $(B)/tests/usb/%: tests/usb/%.c tests/input/p5_sim.h $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(GP_CPPFLAGS) $(CPPFLAGS) -std=c17 $(WARN) -ffp-contract=off $(CFLAGS) -Itests \
	  $(call pc_cflags,$(PKGS_USB)) -o $@ $< $(call pc_libs,$(PKGS_USB)) -lm

# `make check` always builds with -Werror: a warning is a failed check.
# The build part runs in parallel unless the caller already chose a -j.
CHECK_JOBS = $(if $(findstring j,$(firstword $(filter-out --%,$(MAKEFLAGS))))$(findstring jobserver,$(MAKEFLAGS)),,-j$(shell nproc 2>/dev/null || echo 2))
check:
	@$(MAKE) --no-print-directory $(CHECK_JOBS) WERROR=1 check-build
	@$(MAKE) --no-print-directory lint-man
	@sh tests/run build/$(FLAVOUR)-w

.PHONY: check-build
check-build: $(B)/glovepup $(UNIT_TESTS) $(TOOLS) $(USB_EMU) \
             $(if $(SANITIZE),,glovepup)

lint-man:
	@for m in $(MANPAGES); do \
	  out=$$(mandoc -Tlint -W warning $$m 2>&1); \
	  if [ -n "$$out" ]; then echo "$$out"; echo "mandoc -Tlint: $$m is not clean"; exit 1; fi; \
	done; echo "mandoc -Tlint: $(words $(MANPAGES)) man pages clean"

# --- tools, data ---------------------------------------------------------------------
$(B)/tools/%.o: tools/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(CFLAGS_CORE) -c $< -o $@
$(B)/tools/%: $(B)/tools/%.o $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(call pc_libs,$(PKGS_CORE)) -lm
# motion_report replays traces through cmd/run.c, the path of `glovepup replay --headless`.
$(B)/tools/motion_report: $(B)/tools/motion_report.o $(B)/tools/motion_quality.o $(B)/libcmd.a $(BAKED) $(B)/libinput.a $(B)/libcore.a
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(call pc_libs,$(PKGS_CORE) $(PKGS_INPUT)) -lm

# The motion-quality report (core/motion_quality.h defines the metrics) over every committed
# trace, or over MOTION_TRACES.  It reads the built-in defaults and each trace's @config
# lines, never a user's glovepup.conf, so the figures are the same on every machine.
MOTION_TRACES ?= $(sort $(wildcard traces/*.trace)) $(sort $(wildcard tests/traces/*.trace))
# The gait figures are printed beside a motion-capture walk's, measured the same way, when
# the shared fixtures are there (GAIT_REF=  for none).
GAIT_REF ?= $(wildcard ../shared/fixtures/bvh/bnr1_walk_normal_002.bvh)
MOTION_REPORT = mkdir -p $(B)/no-config && GLOVEPUP_DATADIR=$(CURDIR)/data \
                XDG_CONFIG_HOME=$(CURDIR)/$(B)/no-config $(B)/tools/motion_report \
                $(if $(GAIT_REF),--gait-ref $(GAIT_REF)) $(MOTION_TRACES)
motion-report: $(B)/tools/motion_report
	@$(MOTION_REPORT)

# The character, key postures and clips in data/ are made by tools/motiongen.c and
# committed; `make motions` regenerates them (byte-identical unless the tool changed).
motions: $(B)/tools/motiongen
	$(B)/tools/motiongen data

# traces/long-session.trace (320 s, the benchmarks' trace) is tools/tracegen.c's output and
# committed; `make long-trace` regenerates it (byte-identical unless the tool changed).
long-trace: $(B)/tools/tracegen
	$(B)/tools/tracegen 320 > traces/long-session.trace.tmp || \
	  { rm -f traces/long-session.trace.tmp; exit 1; }
	mv traces/long-session.trace.tmp traces/long-session.trace

# --- demo ----------------------------------------------------------------------------
demo: glovepup
	./glovepup demo

# --- docs: docs/screen.png, the README's picture -------------------------------------
# The demo at 80x24, mid-jump, drawn by scripts/screen-png from tmux's capture.  Its tools
# (python3, ImageMagick, DejaVu Sans Mono) are opt-in, installed by scripts/deps --docs
# here; make check never needs them.
docs: glovepup
	@sh scripts/deps --check --docs >/dev/null 2>&1 || sh scripts/deps --docs
	python3 scripts/screen-png docs/screen.png

# --- benchmarks ----------------------------------------------------------------------
$(B)/bench/%.o: tests/bench/%.c $(B)/.flags
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -Itests $(CFLAGS_CORE) $(CFLAGS_TUI) -c $< -o $@
$(B)/bench/%: $(B)/bench/%.o $(LIBS_A)
	$(CC) $(GP_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LIBS_PROG)

bench: glovepup $(BENCHES) $(TOOLS) $(USB_EMU)
	@st=0; echo "== motion-quality report (make motion-report)"; $(MOTION_REPORT) || st=1; \
	sh tests/bench/run $(B) || st=1; exit $$st

# --- fuzzing (clang libFuzzer; FUZZ_SECONDS bounds each harness) ---------------------
FUZZ_SECONDS ?= 60
# TRACE_LOAD_PIECE: traces are read in pieces just over a line's limit, so that short
# inputs cross piece boundaries (fuzz_trace_load)
FUZZ_CFLAGS = -std=c17 -g -O1 -ffp-contract=off -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined $(GP_CPPFLAGS) \
              -DTRACE_LOAD_PIECE=4352 \
              $(call pc_cflags,$(PKGS_CORE) $(PKGS_INPUT))
FUZZ_SRCS   = $(call src_of,core) $(filter-out src/input/p5_hid.c src/input/factory.c,$(call src_of,input))
build/fuzz/%: tests/fuzz/%.c $(FUZZ_SRCS)
	@mkdir -p $(@D)
	$(CLANG) $(FUZZ_CFLAGS) -o $@ $< $(FUZZ_SRCS) $(call pc_libs,$(PKGS_CORE) $(PKGS_INPUT) $(PKGS_OUT)) -lm

# fuzz_bvh_diff holds the BVH reader to the one it replaced (tests/core/bvh_ref.c)
build/fuzz/fuzz_bvh_diff: FUZZ_SRCS += tests/core/bvh_ref.c
build/fuzz/fuzz_bvh_diff: tests/core/bvh_ref.c tests/core/bvh_ref.h

fuzz: $(FUZZERS)
	@for f in $(FUZZERS); do \
	  n=$$(basename $$f); mkdir -p build/fuzz/corpus/$$n; \
	  echo "fuzz: $$n for $(FUZZ_SECONDS) s"; \
	  $$f -max_total_time=$(FUZZ_SECONDS) -max_len=65536 -timeout=10 \
	      build/fuzz/corpus/$$n tests/fuzz/seeds/$${n#fuzz_} || exit 1; \
	done

# --- interop (not part of check: Blender is big, and osc comes from npm) ---------------
interop: glovepup
	@sh tests/interop/run

# --- install -------------------------------------------------------------------------
manifest = $(if $(INSTALL_MANIFEST),printf '%s\n' $(1) >> $(MANIFEST_TMP))
# Every file install writes is listed in INSTALL_MANIFEST (under DESTDIR), and uninstall
# removes exactly those: never a file another install put in a shared place such as the
# system's udev rule.  The package build empties it (debian/rules): dpkg keeps that list.
INSTALL_MANIFEST ?= $(PKGDATADIR)/install-manifest
MANIFEST_TMP = $(DESTDIR)$(INSTALL_MANIFEST).tmp
# The pages name the default PREFIX's paths; installed, they name the install's own.
MAN_PATHS = -e 's|/usr/local/share/glovepup|$(PKGDATADIR)|g' \
            -e 's|/usr/local/share/bash-completion/completions|$(BASHCOMPDIR)|g' \
            -e 's|/usr/local/share/zsh/site-functions|$(ZSHCOMPDIR)|g'
install: $(B)/glovepup
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 \
	  $(DESTDIR)$(PKGDATADIR)
	rm -f $(MANIFEST_TMP)
	$(INSTALL) -m 755 $(B)/glovepup $(DESTDIR)$(BINDIR)/glovepup
	$(call manifest,$(BINDIR)/glovepup)
	for m in $(MANPAGES); do \
	  s=$${m##*.}; $(INSTALL) -d $(DESTDIR)$(MANDIR)/man$$s; \
	  sed $(MAN_PATHS) $$m > $(DESTDIR)$(MANDIR)/man$$s/$${m##*/} || exit 1; \
	  chmod 644 $(DESTDIR)$(MANDIR)/man$$s/$${m##*/}; \
	  $(if $(INSTALL_MANIFEST),echo '$(MANDIR)'/man$$s/$${m##*/} >> $(MANIFEST_TMP);) \
	done
	if [ -d data ]; then \
	  (cd data && find . -type d) | while read d; do $(INSTALL) -d $(DESTDIR)$(PKGDATADIR)/$$d; done; \
	  (cd data && find . -type f | sed 's|^\./||') | while read f; do \
	    $(INSTALL) -m 644 data/$$f $(DESTDIR)$(PKGDATADIR)/$$f || exit 1; \
	    $(if $(INSTALL_MANIFEST),echo '$(PKGDATADIR)'/$$f >> $(MANIFEST_TMP);) \
	  done; \
	fi
	@$(MAKE) --no-print-directory GP_DEPS_TRIED=1 install-udev \
	  $(if $(INSTALL_MANIFEST),GP_MANIFEST='$(MANIFEST_TMP)')
	$(INSTALL) -d $(DESTDIR)$(BASHCOMPDIR) $(DESTDIR)$(ZSHCOMPDIR)
	$(INSTALL) -m 644 completions/glovepup.bash $(DESTDIR)$(BASHCOMPDIR)/glovepup
	$(INSTALL) -m 644 completions/_glovepup $(DESTDIR)$(ZSHCOMPDIR)/_glovepup
	$(call manifest,$(BASHCOMPDIR)/glovepup $(ZSHCOMPDIR)/_glovepup)
	$(if $(INSTALL_MANIFEST),echo '$(INSTALL_MANIFEST)' >> $(MANIFEST_TMP) && \
	  mv -f $(MANIFEST_TMP) $(DESTDIR)$(INSTALL_MANIFEST))

endif

# The udev rule, apart from the build so that it needs no libraries (tests/cli/udev.sh
# runs it).  A real install (root, no DESTDIR) reloads udev and re-triggers a plugged-in
# P5, so it works without a replug; a packager's (DESTDIR) leaves that to the package.
# Without root a local install cannot write udev's directory: it says what root must run.
UDEV_TRIGGER = udevadm trigger --subsystem-match=usb --attr-match=idVendor=0d7f
install-udev:
	@d='$(DESTDIR)$(UDEVDIR)'; \
	if [ -z '$(DESTDIR)' ] && [ "$$(id -u)" != 0 ] && \
	   ! { mkdir -p "$$d" 2>/dev/null && [ -w "$$d" ]; }; then \
	  echo "install-udev: not root, so udev/$(UDEV_RULE) is not installed; as root run:"; \
	  echo "  $(INSTALL) -D -m 644 $(CURDIR)/udev/$(UDEV_RULE) $(UDEVDIR)/$(UDEV_RULE)"; \
	  echo "  udevadm control --reload-rules && $(UDEV_TRIGGER)"; \
	  exit 0; \
	fi; \
	echo "$(INSTALL) -D -m 644 udev/$(UDEV_RULE) $$d/$(UDEV_RULE)"; \
	$(INSTALL) -D -m 644 udev/$(UDEV_RULE) "$$d/$(UDEV_RULE)" || exit 1; \
	if [ -n '$(GP_MANIFEST)' ]; then echo '$(UDEVDIR)/$(UDEV_RULE)' >> '$(GP_MANIFEST)'; fi; \
	if [ -n '$(DESTDIR)' ]; then exit 0; fi; \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "install-udev: not root, so udev was not told; as root run:"; \
	  echo "  udevadm control --reload-rules && $(UDEV_TRIGGER)"; \
	  exit 0; \
	fi; \
	if ! command -v udevadm >/dev/null 2>&1; then \
	  echo "install-udev: no udevadm here, so udev was not told; replug the glove's tower"; \
	  exit 0; \
	fi; \
	echo "install-udev: reloading udev's rules and re-triggering plugged-in P5 gloves"; \
	udevadm control --reload-rules && $(UDEV_TRIGGER) || \
	  echo "install-udev: udevadm failed (is udev running?); replug the glove's tower instead"

# With the manifest: its files, then the package's own directories they leave empty.  Without one (an
# install older than the manifest) the files this tree installs, except the udev rule,
# which may be the system's: `make uninstall-udev` removes that on purpose.
uninstall:
	@m='$(DESTDIR)$(INSTALL_MANIFEST)'; \
	if [ -n '$(INSTALL_MANIFEST)' ] && [ -f "$$m" ]; then \
	  list=$$(cat "$$m") || exit 1; \
	  printf '%s\n' "$$list" | while IFS= read -r f; do rm -f "$(DESTDIR)$$f" || exit 1; done || exit 1; \
	  echo "uninstall: removed the $$(printf '%s\n' "$$list" | wc -l | tr -d ' ') files $$m listed"; \
	  printf '%s\n' "$$list" | sed 's|/[^/]*$$||' | sort -ru | while IFS= read -r d; do \
	    case "$$d/" in '$(PKGDATADIR)'/*) rmdir "$(DESTDIR)$$d" 2>/dev/null ;; esac; \
	  done; \
	else \
	  echo "uninstall: no $$m, so the files this tree installs (never the udev rule)"; \
	  rm -f $(DESTDIR)$(BINDIR)/glovepup; \
	  for p in $(MANPAGES); do s=$${p##*.}; rm -f $(DESTDIR)$(MANDIR)/man$$s/$${p##*/}; done; \
	  rm -rf $(DESTDIR)$(PKGDATADIR); \
	  rm -f $(DESTDIR)$(BASHCOMPDIR)/glovepup $(DESTDIR)$(ZSHCOMPDIR)/_glovepup; \
	fi; \
	rmdir $(DESTDIR)$(PKGDATADIR) 2>/dev/null; true

# The rule alone, from the directory install-udev puts it in.
uninstall-udev:
	rm -f $(DESTDIR)$(UDEVDIR)/$(UDEV_RULE)

# --- Debian package ------------------------------------------------------------------
# `make deb`: debian/ built by dpkg-buildpackage from a copy of the tree, then lintian;
# the package lands in build/deb.  `scripts/deps --deb` installs the tools.
deb:
	@sh scripts/deb

clean:
	rm -rf build glovepup glovepup.tmp

-include $(shell find build -name '*.d' -type f 2>/dev/null)
