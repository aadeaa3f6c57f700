# imaginav: the entry point. Every target installs what is missing and builds first.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE_FLAGS ?=
BENCH_MODULES = sensing

.PHONY: all deps configure build test bench experiment format format-check clean

all: build

deps:
	@./scripts/deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	@mkdir -p results/bench
	@for m in $(BENCH_MODULES); do \
	  echo "== bench_$$m"; \
	  $(BUILD)/bin/bench_$$m --benchmark_out=results/bench/$$m.json.tmp --benchmark_out_format=json \
	    && mv results/bench/$$m.json.tmp results/bench/$$m.json || exit 1; \
	done

experiment: build
	@echo "make experiment: the experiment runner lands with a later issue (experiments)." >&2
	@exit 1

FORMAT_FILES = $(shell git ls-files '*.cpp' '*.h')
format-check: deps
	clang-format --dry-run --Werror $(FORMAT_FILES)

format: deps
	clang-format -i $(FORMAT_FILES)

clean:
	rm -rf $(BUILD)
