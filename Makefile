# The front door. `make run` and `make test` are the two commands of the README.
BUILD_DIR ?= build
BUILD_TYPE ?= RelWithDebInfo
JOBS ?= $(shell nproc)
LISTEN ?= 127.0.0.1:50051

.PHONY: all deps configure build test run bench clean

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
	  echo "orientd is not built yet (the service lands with issue #3)"; exit 1; \
	fi

# Benchmarks, with results to copy into docs/performance.md. Run on a quiet machine.
bench: build
	$(BUILD_DIR)/bin/orient_core_bench --benchmark_min_time=0.3 --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD_DIR)

# Starts orientd on a free loopback port, runs both samples (client/examples/demo.sh), stops it.
.PHONY: demo
demo: build
	@bash client/examples/demo.sh $(BUILD_DIR)
