# parvo: two commands.
#   make run    install what is missing, build, run every lesson, write PNGs under out/
#   make test   install what is missing, lint, run the whole test suite under lavapipe
# Also: make deps, make build, make lint, make report, make bench, make clean.

SHELL := /bin/bash
CARGO ?= cargo

# Debian/Ubuntu packages and why each is needed.
PKG_BUILD := build-essential libshaderc-dev glslang-dev spirv-tools
PKG_RUN   := libvulkan1 mesa-vulkan-drivers
PKG_TEST  := vulkan-validationlayers
PACKAGES  := $(PKG_BUILD) $(PKG_RUN) $(PKG_TEST)

# Lessons, in the order of the course slides, then the two assignments.
LESSONS := $(basename $(notdir $(wildcard samples/[0-9][0-9]_*.rs))) \
           $(basename $(notdir $(wildcard samples/task*.rs)))
REPORTS := $(basename $(notdir $(wildcard samples/report_*.rs)))

.PHONY: run test deps build lint report bench clean

deps:
	@missing=""; \
	for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; done; \
	if [ -z "$$missing" ]; then echo "deps: all system packages present"; exit 0; fi; \
	if ! command -v apt-get >/dev/null; then \
	  echo "deps: missing:$$missing. Not a Debian/Ubuntu system: install the equivalents by hand"; \
	  echo "      (a C++ compiler, shaderc+glslang+SPIRV-Tools static libraries, the Vulkan loader, Mesa lavapipe, Vulkan validation layers)."; exit 1; fi; \
	echo "deps: installing:$$missing"; \
	echo "      build-essential, libshaderc-dev, glslang-dev, spirv-tools: compile GLSL at build time (static link, see .cargo/config.toml)"; \
	echo "      libvulkan1: the Vulkan loader; mesa-vulkan-drivers: lavapipe, the CPU Vulkan driver"; \
	echo "      vulkan-validationlayers: every lesson and test runs with validation on"; \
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

# OBJ loading: MeshObjFile (serial and parallel) against bare tobj on generated scan-like,
# modelled and awkward files of 100k, 1M and 2M triangles, plus the real files of glmark2-data and
# assimp-testmodels where installed: speed, time per step, peak memory. Tables to stdout, CSV and
# Markdown to out/report/.
# Takes a few minutes; not part of `make test`.
bench: deps
	$(CARGO) run --release --example bench_obj_load -- --out out/report

clean:
	rm -rf out target/screenshots
