# parvo: two commands.
#   make run    install what is missing, build, run every lesson, write PNGs under out/
#   make test   install what is missing, lint, run the whole test suite under lavapipe
# Also: make deps, make build, make lint, make report, make bench, make clean.

SHELL := /bin/bash
CARGO ?= cargo

# Debian/Ubuntu packages and why each is needed.
PKG_BUILD := build-essential libshaderc-dev glslang-dev spirv-tools
PKG_RUN   := libvulkan1 mesa-vulkan-drivers
# --window: the X11 libraries winit loads at run time (a desktop has them already).
PKG_WINDOW := libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0
PKG_TEST  := vulkan-validationlayers xvfb xdotool x11-apps
PACKAGES  := $(PKG_BUILD) $(PKG_RUN) $(PKG_WINDOW) $(PKG_TEST)

# Lessons, in the order of the course slides, then the two assignments.
LESSONS := $(basename $(notdir $(wildcard samples/[0-9][0-9]_*.rs))) \
           $(basename $(notdir $(wildcard samples/task*.rs)))
REPORTS := $(basename $(notdir $(wildcard samples/report_*.rs)))

.PHONY: run test deps build lint report bench window-timing clean

deps:
	@missing=""; \
	for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "deps: all system packages present"; exit 0; fi; \
	if ! command -v apt-get >/dev/null; then \
	  echo "deps: missing:$$missing. Not a Debian/Ubuntu system: install the equivalents by hand"; \
	  echo "      (a C++ compiler, shaderc+glslang+SPIRV-Tools static libraries, the Vulkan loader, Mesa lavapipe, Vulkan validation layers,"; \
	  echo "      the X11 client libraries, and for the window tests Xvfb, xdotool and xwd)."; exit 1; fi; \
	echo "deps: installing:$$missing"; \
	echo "      build-essential, libshaderc-dev, glslang-dev, spirv-tools: compile GLSL at build time (static link, see .cargo/config.toml)"; \
	echo "      libvulkan1: the Vulkan loader; mesa-vulkan-drivers: lavapipe, the CPU Vulkan driver"; \
	echo "      vulkan-validationlayers: every lesson and test runs with validation on"; \
	echo "      libx11-6 ... libxkbcommon-x11-0: what winit loads for --window"; \
	echo "      xvfb, xdotool, x11-apps (xwd): the window tests run lessons on a virtual X server, type keys and capture it"; \
	sudo=""; [ "$$(id -u)" = 0 ] || sudo=sudo; \
	$$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq $$missing

build: deps
	$(CARGO) build --release --examples

run: build
	@set -e; for l in $(LESSONS); do echo "== $$l"; ./target/release/examples/$$l; done
	@echo; echo "Images written:"; ls -1 out/*.png

lint:
	$(CARGO) fmt --check
	$(CARGO) clippy --all-targets --release -- -D warnings

# The whole suite in release (lavapipe renders the same either way; release keeps CPU-side
# reference code fast), then the OBJ tests again in debug, where integer overflow panics and
# debug assertions are on: malformed input must give errors, never panics, in both.
test: deps lint
	$(CARGO) test --release
	$(CARGO) test --test mesh_obj --test mesh_obj_robustness --test tobj_gaps

report: build
	@mkdir -p out/report
	@set -e; for r in $(REPORTS); do echo "== $$r"; ./target/release/examples/$$r; done

# OBJ loading speed: MeshObjFile against bare tobj on a generated file of a million triangles.
bench: build
	./target/release/examples/bench_obj_load

# Every lesson that opens a window: 600 frames at 800x600 on a virtual X server, validation
# off (the layer's checks would be timed too), printing CPU and GPU ms per frame, frames per
# second and the Vulkan objects and allocations made after the first frame (docs/window.md).
WINDOW_LESSONS := 01_texture_quad 05_magnification 06_mipmaps 07_trilinear_anisotropic task6_earth task7_mesh_obj
window-timing: build
	@set -e; for l in $(WINDOW_LESSONS); do \
	  PARVO_VALIDATION=0 xvfb-run -a -s "-screen 0 1280x1024x24" \
	    ./target/release/examples/$$l --window --frames 600 --window-size 800x600 2>/dev/null; done

clean:
	rm -rf out target/screenshots
