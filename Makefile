# tristereo — the two commands of the README, and a few more.
#   make demo    build and run the main job on built-in data (Middlebury cones)
#   make test    build everything and run the whole test suite
#   make bench   the benchmarks, with OpenCV's StereoSGBM in the same run
# Each installs the Debian packages it needs when they are missing (apt-get when root,
# otherwise it prints the one apt line to run), then configures and builds in Release.

BUILD   ?= build
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

BASE_PACKAGES  := cmake g++ make pkg-config libxsimd-dev libeigen3-dev libstb-dev catch2 libbenchmark-dev
BENCH_PACKAGES := $(BASE_PACKAGES) libopencv-dev

.PHONY: all build demo test bench deps deps-bench configure clean

all: build

define ensure_packages
	@missing=""; for p in $(1); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    export DEBIAN_FRONTEND=noninteractive; \
	    apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing >/dev/null || exit 1; \
	  else \
	    echo "missing Debian packages; run:  sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi
endef

deps:
	$(call ensure_packages,$(BASE_PACKAGES))

deps-bench:
	$(call ensure_packages,$(BENCH_PACKAGES))

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/examples/tristereo demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: deps-bench configure
	cmake --build $(BUILD) -j $(JOBS) --target tristereo_benchmarks
	$(BUILD)/benchmarks/tristereo_benchmarks --benchmark_min_time=0.5

clean:
	rm -rf $(BUILD)
