# tristereo — the two commands of the README, and a few more.
#   make demo    build the tool alone (with the demo's pipelines only) and run the main job on
#                built-in data (Middlebury cones); its outputs go to $(BUILD)/demo (DEMO_OUT=DIR)
#   make test    build the tests, the tool and the examples, and run the whole test suite
#   make bench   the benchmarks, with OpenCV's StereoSGBM in the same run
#   make python  the Python module, into $(BUILD)/python (PYTHONPATH=$(BUILD)/python python3)
#   make format  clang-format every C++ file (make test fails on an unformatted one)
# Each installs the Debian packages it needs when they are missing (apt-get when root,
# otherwise it prints the one apt line to run), then configures and builds in Release.

BUILD   ?= build
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

BASE_PACKAGES  := cmake g++ make pkg-config libxsimd-dev libeigen3-dev libstb-dev catch2 libbenchmark-dev \
                  libcli11-dev nlohmann-json3-dev clang-format
# The Python module (python/, pybind11) and its tests (pytest) and example (matplotlib, cv2).
PYTHON_PACKAGES := pybind11-dev python3-dev python3-numpy
# OpenCV: the adapter's test and example (include/tristereo/opencv.hpp), and the benchmarks'
# StereoSGBM; the library itself never needs it
TEST_PACKAGES  := $(BASE_PACKAGES) libopencv-dev $(PYTHON_PACKAGES) python3-pytest python3-matplotlib python3-opencv
BENCH_PACKAGES := $(BASE_PACKAGES) libopencv-dev
# The interpreter the module is built for: Debian's, whose packages the lines above install.
PYTHON ?= $(firstword $(wildcard /usr/bin/python3) python3)

.PHONY: all build demo test bench python deps deps-test deps-bench deps-python configure clean format
.PHONY: check-sanitize fuzz check-aarch64 check-threads deps-fuzz deps-aarch64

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

deps-test:
	$(call ensure_packages,$(TEST_PACKAGES))

deps-bench:
	$(call ensure_packages,$(BENCH_PACKAGES))

deps-python:
	$(call ensure_packages,$(BASE_PACKAGES) $(PYTHON_PACKAGES))

# The tool's pipeline families (examples/CMakeLists.txt): all, except for the demo's build.
TOOL_FAMILIES ?= all

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DTRISTEREO_TOOL_FAMILIES="$(TOOL_FAMILIES)" \
	  -DPython_EXECUTABLE=$(PYTHON) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

DEMO_OUT ?= $(BUILD)/demo

# the demo's pipelines only (the 9x7 census, two cameras): `make build` adds the others
demo: TOOL_FAMILIES = 9x7_2
demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target tristereo_cli
	$(BUILD)/examples/tristereo demo --out $(DEMO_OUT)

# what the suite runs: the tests, the tool and the examples (not the benchmarks: make bench)
test: deps-test configure
	cmake --build $(BUILD) -j $(JOBS) --target tristereo_tests
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(BUILD)/tests/arch_coverage

bench: deps-bench configure
	cmake --build $(BUILD) -j $(JOBS) --target tristereo_benchmarks
	$(BUILD)/benchmarks/tristereo_benchmarks --benchmark_min_time=0.5

# the module and the tool's pipelines it runs (all families: a few minutes on 2 cores)
python: deps-python configure
	cmake --build $(BUILD) -j $(JOBS) --target tristereo_python
	@PYTHONPATH=$(BUILD)/python $(PYTHON) -c "import tristereo; print('tristereo', tristereo.__version__, 'for Python: PYTHONPATH=$(BUILD)/python $(PYTHON)')"

clean:
	rm -rf $(BUILD)

# clang-format over every C++ file of the project (make test checks that nothing changes).
format:
	$(call ensure_packages,clang-format)
	git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

# ---------------------------------------------------------------- hardening (issue 9)
#   make check-sanitize   the whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make fuzz             libFuzzer harnesses (tests/fuzz), FUZZ_SECONDS each (clang)
#   make check-aarch64    the portable tests cross-compiled for AArch64 (NEON), run under qemu-user
#   make check-threads    the thread tests under ThreadSanitizer (x86-64; not in CI)
# Each in its own build folder, with the packages it needs installed like `deps` does.
SANITIZE_BUILD ?= build-sanitize
FUZZ_BUILD     ?= build-fuzz
AARCH64_BUILD  ?= build-aarch64
TSAN_BUILD     ?= build-tsan
FUZZ_SECONDS   ?= 20
FUZZ_RSS_MB    ?= 2048
FUZZ_FLAGS     ?=
FUZZ_OPT       ?= -O1
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
SANITIZE_ENV   := ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
                  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
FUZZ_PACKAGES    := $(BASE_PACKAGES) clang-14 libclang-rt-14-dev
AARCH64_PACKAGES := $(BASE_PACKAGES) g++-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
FUZZ_HARNESSES   := fuzz_binocular fuzz_trinocular fuzz_polarized fuzz_image fuzz_pfm fuzz_pgm

deps-fuzz:
	$(call ensure_packages,$(FUZZ_PACKAGES))

deps-aarch64:
	$(call ensure_packages,$(AARCH64_PACKAGES))

# -Og: builds three times faster than -O1 with the sanitizers (the per-arch test programs
# dominate) and runs the suite fast enough. GCC's -Wmaybe-uninitialized gives false positives in
# sanitized code at low optimization (in Eigen's and GCC's own AVX-512 headers): off here only.
# Left out as they would only repeat another step: the benchmarks, the consumer projects (built
# with their own flags), the per-arch programs of arches this CPU cannot run, and the fuzz
# replays (`make fuzz` runs every seed and regression first, under the same sanitizers).
# Per-arch tests for one arch of each vector width (SANITIZE_ARCHS: 16, 32 and 64 bytes on
# x86-64): what the sanitizers check, the loads and stores and the scalar code, is the same
# for the arches of one width, which differ in instructions. The tool's pipelines are
# compiled uninstrumented (library code, checked here through the library's tests), and only
# the families the suite runs (the 9x7 census, two and three cameras: the other windows are
# the same code, which the per-arch tests check under the sanitizers).
SANITIZE_ARCHS ?= $(if $(filter x86_64,$(shell uname -m)),sse2;avx2;avx512_icelake)
check-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1" \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS) -Wno-maybe-uninitialized" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  -DTRISTEREO_BUILD_BENCHMARKS=OFF -DTRISTEREO_WITH_OPENCV=OFF -DTRISTEREO_CONSUMER_TESTS=OFF -DTRISTEREO_WITH_PYTHON=OFF \
	  -DTRISTEREO_TEST_ONLY_RUNNABLE_ARCHS=ON -DTRISTEREO_FUZZ_REPLAYS=OFF -DTRISTEREO_TOOL_PIPELINE_OPTIONS=-fno-sanitize=all \
	  -DTRISTEREO_TOOL_FAMILIES="9x7_2;9x7_3" \
	  $(if $(SANITIZE_ARCHS),-DTRISTEREO_TEST_ARCHS="$(SANITIZE_ARCHS)") $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS)

# Each harness runs FUZZ_SECONDS from its committed seeds (tests/fuzz/corpus/<harness>, read
# only); what it finds goes to $(FUZZ_BUILD)/corpus/<harness>, crashes to $(FUZZ_BUILD)/crashes.
# FUZZ_FLAGS: more libFuzzer options (CI passes -seed=1, so that its run is repeatable).
# FUZZ_OPT: the harnesses' optimization (-O1; CI's smoke run -O0, see tests/fuzz/CMakeLists.txt).
# A crash fails the target; copy the input to tests/fuzz/regressions/<harness>/ (replayed by
# the fuzz_replay tests of every build) and fix it.
fuzz: deps-fuzz
	cmake -S tests/fuzz -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DTRISTEREO_FUZZ_OPTIMIZATION=$(FUZZ_OPT) $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@mkdir -p $(FUZZ_BUILD)/crashes; status=0; \
	for h in $(FUZZ_HARNESSES); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$h; \
	  seeds="tests/fuzz/corpus/$$h"; [ -d tests/fuzz/regressions/$$h ] && seeds="$$seeds tests/fuzz/regressions/$$h"; \
	  start=$$(date +%s); \
	  $(SANITIZE_ENV) $(FUZZ_BUILD)/$$h -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=$(FUZZ_RSS_MB) -timeout=25 \
	    -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crashes/$$h- $(FUZZ_FLAGS) \
	    $(FUZZ_BUILD)/corpus/$$h $$seeds >$(FUZZ_BUILD)/$$h.log 2>&1 || { status=1; echo "fuzz: $$h FAILED"; tail -40 $(FUZZ_BUILD)/$$h.log; }; \
	  echo "fuzz: $$h: $$(($$(date +%s) - start)) s, $$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZ_BUILD)/$$h.log) executions," \
	    "$$(sed -n 's/^stat::new_units_added: *//p' $(FUZZ_BUILD)/$$h.log) new inputs, corpus $$(find $(FUZZ_BUILD)/corpus/$$h $$seeds -type f | wc -l) files"; \
	done; exit $$status

# The tests labelled `portable` (tests/hardening.cmake: the per-arch stage, trinocular and
# polarization tests built for neon64, pipeline_test, io_test, the hardening tests and the fuzz
# replays), cross-compiled and run under qemu-aarch64 (the toolchain's CMAKE_CROSSCOMPILING_EMULATOR).
check-aarch64: deps-aarch64
	cmake -S . -B $(AARCH64_BUILD) -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
	  -DTRISTEREO_BUILD_BENCHMARKS=OFF -DTRISTEREO_INSTALL=OFF -DTRISTEREO_NATIVE=OFF -DTRISTEREO_WITH_OPENCV=OFF $(CMAKE_FLAGS)
	cmake --build $(AARCH64_BUILD) -j $(JOBS) --target tristereo_portable_tests
	cd $(AARCH64_BUILD) && ctest --output-on-failure -j $(JOBS) -L portable

# The tests tagged [threads] (the SGM strips' wavefront, the pipelines on a thread pool) under
# ThreadSanitizer: the strips share their row state without locks, and a race there would show
# as a wrong pixel only now and then. A few minutes; run it after touching the sweeps'
# synchronisation, core/executor.hpp or core/thread_pool.hpp.
check-threads: deps
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
	  -DTRISTEREO_BUILD_BENCHMARKS=OFF -DTRISTEREO_WITH_OPENCV=OFF $(CMAKE_FLAGS)
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target pipeline_test arch_tests_sse2
	TSAN_OPTIONS=halt_on_error=1 $(TSAN_BUILD)/tests/pipeline_test "[threads]"
	TSAN_OPTIONS=halt_on_error=1 $(TSAN_BUILD)/tests/arch_tests_sse2 "[threads]"
