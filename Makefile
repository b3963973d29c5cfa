# The two commands of the README's Quick start, and a few more. Each does its own set-up.
PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= $(shell nproc)
HESA   := $(BUILD)/apps/hesa

.PHONY: run test deps configure build bench asan-test fuzz clean help

help:
	@echo "make run    - run the main job on the built-in simulated HESA (no hardware)"
	@echo "make test   - build and run every test"
	@echo "make bench  - build and run the benchmarks (see BENCHMARKS.md)"
	@echo "make asan-test - unit tests under Address + UndefinedBehavior sanitizers"
	@echo "make fuzz   - every libFuzzer target for 30 s (clang, fuzz preset)"

deps:
	@bash scripts/install-deps.sh

$(BUILD)/build.ninja: CMakeLists.txt CMakePresets.json
	cmake --preset $(PRESET)

configure: deps $(BUILD)/build.ninja

build: configure
	cmake --build $(BUILD) -j $(JOBS)

run: build
	@bash scripts/run-default.sh $(HESA)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	@bash scripts/run-benchmarks.sh $(BUILD)

asan-test: deps
	cmake --preset asan
	cmake --build build/asan -j $(JOBS) --target unit_tests
	ctest --preset asan -j $(JOBS)

fuzz: deps
	bash scripts/run-fuzzers.sh 30

clean:
	rm -rf build
