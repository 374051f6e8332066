# parvo: two commands.
#   make run    install what is missing, build, run every lesson, write PNGs under out/
#   make test   install what is missing, lint, run the whole test suite under lavapipe
# Also: make deps, make build, make lint, make report, make bench, make gpu-check,
#       make new-crate DIR=../my_task6, make clean.
#
# Programs run through `cargo run`, so a target folder moved by CARGO_TARGET_DIR (or by
# cargo's configuration) is honoured; nothing here assumes ./target.

SHELL := /bin/bash
CARGO ?= cargo

# Debian/Ubuntu packages and why each is needed.
PKG_BUILD := build-essential libshaderc-dev glslang-dev spirv-tools
PKG_RUN   := libvulkan1 mesa-vulkan-drivers
# --window: the X11 libraries winit loads at run time (a desktop has them already).
PKG_WINDOW := libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0
PKG_TEST  := vulkan-validationlayers jq xvfb xdotool x11-apps
PACKAGES  := $(PKG_BUILD) $(PKG_RUN) $(PKG_WINDOW) $(PKG_TEST)

# Lessons, in the order of the course slides, then the two assignments.
LESSONS := $(basename $(notdir $(sort $(wildcard samples/[0-9][0-9]_*.rs)))) \
           $(basename $(notdir $(sort $(wildcard samples/task*.rs))))
REPORTS := $(basename $(notdir $(sort $(wildcard samples/report_*.rs))))
RUN     := $(CARGO) run --release --quiet --example

# Cargo's target folder, as cargo itself reports it (CARGO_TARGET_DIR included).
TARGET_DIR = $(shell $(CARGO) metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')

.PHONY: run test deps build lint report bench gpu-check new-crate window-timing clean

deps:
	@missing=""; \
	for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "deps: all system packages present"; exit 0; fi; \
	if ! command -v apt-get >/dev/null; then \
	  echo "deps: missing:$$missing. Not a Debian/Ubuntu system: install the equivalents by hand"; \
	  echo "      (a C++ compiler, shaderc+glslang+SPIRV-Tools static libraries, the Vulkan loader, Mesa lavapipe,"; \
	  echo "      Vulkan validation layers, jq, the X11 client libraries, and for the window tests Xvfb, xdotool and xwd)."; exit 1; fi; \
	echo "deps: installing:$$missing"; \
	echo "      build-essential, libshaderc-dev, glslang-dev, spirv-tools: compile GLSL at build time (static link, see .cargo/config.toml)"; \
	echo "      libvulkan1: the Vulkan loader; mesa-vulkan-drivers: lavapipe, the CPU Vulkan driver"; \
	echo "      vulkan-validationlayers: every lesson and test runs with validation on"; \
	echo "      jq: make lint reads the rust-version fields of cargo metadata"; \
	echo "      libx11-6 ... libxkbcommon-x11-0: what winit loads for --window"; \
	echo "      xvfb, xdotool, x11-apps (xwd): the window tests run lessons on a virtual X server, type keys and capture it"; \
	sudo=""; [ "$$(id -u)" = 0 ] || sudo=sudo; \
	$$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq $$missing

build: deps
	$(CARGO) build --release --examples

run: build
	@set -e; for l in $(LESSONS); do echo "== $$l"; $(RUN) $$l; done
	@echo; echo "Images written:"; ls -1 out/*.png

lint:
	$(CARGO) fmt --all --check
	rustfmt --edition 2021 --check starter/build.rs starter/src/main.rs
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings
	# The library as a student's crate uses it: without clap, FLIP and plotters.
	$(CARGO) clippy --lib --release --no-default-features -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps --release --workspace
	tools/check_rust_version.sh
	tools/check_links.sh

# The lesson programs, then the whole suite in release (lavapipe renders the same either way; release keeps CPU-side
# reference code fast), then the OBJ tests again in debug, where integer overflow panics and
# debug assertions are on: malformed input must give errors, never panics, in both. (Those
# three tests use neither clap nor FLIP nor plotters, so the debug build leaves them out: it
# is about 40 % less CPU time.) Then the fuzz target is built (not run: running it needs
# nightly) on the debug build's dependencies, and gpu-check compares lavapipe with its own
# references, which must pass.
# The debug pass compiles the dependencies unoptimised: it checks parvo's own code (opt-level 1,
# overflow checks and debug assertions on, as `cargo test` without --release), and its inputs
# are small. That halves its build (2.6 to 1.5 min on 2 cores; the fuzz build 53 to 26 s). A
# plain `cargo run` keeps the optimised dependencies of the dev profile in Cargo.toml.
DEBUG_PASS := --config 'profile.dev.package."*".opt-level=0'

test: deps lint
	# The lesson programs themselves: tests that run them (best practices) need them built, and
	# `cargo test` builds only the test harness of an example whose tests sit in its file.
	$(CARGO) build --release --examples
	$(CARGO) test --release --workspace
	$(CARGO) test $(DEBUG_PASS) --no-default-features --test mesh_obj --test mesh_obj_robustness --test tobj_gaps
	@# --locked: fuzz/Cargo.lock must be current. After a dependency change in parvo, refresh it
	@# with `cp Cargo.lock fuzz/Cargo.lock && cargo build --manifest-path fuzz/Cargo.toml`.
	CARGO_TARGET_DIR="$(TARGET_DIR)" $(CARGO) build $(DEBUG_PASS) --locked --manifest-path fuzz/Cargo.toml
	$(RUN) gpu_check -- --device lavapipe --out "$(TARGET_DIR)/tmp/gpu-check-lavapipe"

report: build
	@mkdir -p out/report
	@set -e; for r in $(REPORTS); do echo "== $$r"; $(RUN) $$r; done

# OBJ loading: MeshObjFile (serial and parallel) against bare tobj on generated scan-like,
# modelled and awkward files of 100k, 1M and 2M triangles, plus the real files of glmark2-data and
# assimp-testmodels where installed: speed, time per step, peak memory. Tables to stdout, CSV and
# Markdown to out/report/.
# Takes a few minutes; not part of `make test`.
bench: deps
	$(CARGO) run --release --example bench_obj_load -- --out out/report

# Every lesson on the first GPU (not lavapipe), validation required, each picture compared
# with its lavapipe reference by FLIP (samples/gpu_check.rs). Without a GPU it says so, exit 0.
gpu-check: build
	$(RUN) gpu_check

# A crate of your own on parvo, outside this folder: make new-crate DIR=../my_task6
new-crate:
	@[ -n "$(DIR)" ] || { echo "usage: make new-crate DIR=../my_task6"; exit 2; }
	tools/new_crate.sh "$(DIR)"

# Every lesson that opens a window: 600 frames at 800x600 on a virtual X server, validation
# off (the layer's checks would be timed too), printing CPU and GPU ms per frame, frames per
# second and the Vulkan objects and allocations made after the first frame (docs/window.md).
# Lesson 04's X-ray takes most of the time: about a second per frame at 800x600 on lavapipe.
WINDOW_LESSONS := 01_texture_quad 02_projected_uvs 03_tiling 04_texture_dimensions 05_magnification 06_mipmaps 07_trilinear_anisotropic 08_bicubic 09_texture_material 10_normal_mapping task6_earth task7_mesh_obj
window-timing: build
	@set -e; for l in $(WINDOW_LESSONS); do \
	  PARVO_VALIDATION=0 xvfb-run -a -s "-screen 0 1280x1024x24" \
	    $(RUN) $$l -- --window --frames 600 --window-size 800x600 2>/dev/null; done

clean:
	rm -rf out "$(TARGET_DIR)/tmp/screenshots" "$(TARGET_DIR)/tmp/robustness-failures"
