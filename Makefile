# The front door. `make run` and `make test` are the two commands of the README.
BUILD_DIR ?= build
BUILD_TYPE ?= RelWithDebInfo
JOBS ?= $(shell nproc)
LISTEN ?= 127.0.0.1:50051

.PHONY: all deps configure build test run bench clean test-sanitize fuzz format package image-test

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

run: build
	@if [ -x $(BUILD_DIR)/bin/orientd ]; then \
	  exec $(BUILD_DIR)/bin/orientd --listen=$(LISTEN); \
	else \
	  echo "orientd was not built: see the build output above"; exit 1; \
	fi

# Benchmarks, with results to copy into docs/performance.md. Run on a quiet machine.
bench: build
	$(BUILD_DIR)/bin/orient_core_bench --benchmark_min_time=0.3 --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true
	$(BUILD_DIR)/bin/orient_load --seconds=1 --rounds=7
	$(BUILD_DIR)/bin/orient_load --record=imu --modes=stream,unary --seconds=1 --rounds=5
	ORIENT_PYTHON_DIR=$(BUILD_DIR)/python /usr/bin/python3 bench/h2load_unary.py \
	  --orientd=$(BUILD_DIR)/bin/orientd --echo=$(BUILD_DIR)/bin/orient_echo --rounds=5
	/usr/bin/python3 bench/scipy_compare.py --bench=$(BUILD_DIR)/bin/orient_core_bench
	ORIENT_PYTHON_DIR=$(BUILD_DIR)/python /usr/bin/python3 bench/python_stream.py \
	  --orientd=$(BUILD_DIR)/bin/orientd --rounds=5 --seconds=2

clean:
	rm -rf $(BUILD_DIR)

# The Debian packages orient, orient-dev and python3-orient, in $(BUILD_DIR), from the install
# rules (cmake/package.cmake; docs/deploy.md, "Debian package and systemd").
package: build
	cd $(BUILD_DIR) && cpack
	@ls -l $(BUILD_DIR)/*.deb

# Builds every image of docker/Dockerfile with docker or podman and runs them on loopback,
# checked from outside (scripts/image-test.sh; docs/deploy.md). Needs a working engine: on the
# project's sandbox machines, run ../shared/tools/container-runtime.sh as root once first.
image-test: build
	bash scripts/image-test.sh $(BUILD_DIR)

# Lays out every C++ file as .clang-format says (clang-format 14); make test checks it.
format:
	@bash scripts/check-format.sh --fix

# Starts orientd on a free loopback port, runs both samples (client/examples/demo.sh), stops it.
.PHONY: demo
demo: build
	@bash client/examples/demo.sh $(BUILD_DIR)

# The whole ctest suite under ASan + UBSan (float-divide-by-zero and float-cast-overflow
# included, every report fatal), in its own build dir. See docs/reliability.md.
SANITIZE_DIR ?= build-sanitize
test-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DORIENT_SANITIZE=ON
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS)

# Each libFuzzer target (tests/fuzz) for FUZZ_SECONDS, built by clang with ASan + UBSan in
# its own build dir; prints executions and coverage. See docs/reliability.md.
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= spec csv convert detect
# clang and libFuzzer are not in scripts/install-deps.sh (`make test` replays the corpus with
# g++); on Debian: apt-get install clang libclang-rt-14-dev.
fuzz: deps
	@command -v clang++ >/dev/null || { echo "make fuzz needs clang++ (apt-get install clang libclang-rt-14-dev)"; exit 1; }
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DORIENT_FUZZ=ON
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target orient_fuzzers
	bash tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
