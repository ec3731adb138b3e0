# The two commands of the README. Both install what is missing, configure and build first.
#   make demo   plan the embedded default mission into out/demo
#   make test   run the whole test suite
# Hardening (docs/hardening.md; clang and its sanitizer runtimes from Debian):
#   make sanitize  the whole suite under ASan+UBSan (build-asan/)
#   make tsan      the actor, runtime, session and daemon tests under ThreadSanitizer (build-tsan/)
#   make fuzz      build the libFuzzer harnesses (build-fuzz/), run each for FUZZ_SECONDS
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
FUZZ_SECONDS ?= 60

.PHONY: all setup setup-hardening configure build demo test bench sanitize tsan fuzz clean

all: build

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/meander plan --out out/demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

setup-hardening: setup
	@bash scripts/setup.sh --hardening

sanitize: setup-hardening
	JOBS=$(JOBS) bash scripts/sanitize.sh asan

tsan: setup-hardening
	JOBS=$(JOBS) bash scripts/sanitize.sh tsan

fuzz: setup-hardening
	@cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DMEANDER_FUZZ=ON >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzzers
	FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh

bench: build
	$(BUILD)/bin/meander bench paper
	$(BUILD)/bin/meander bench throughput
	$(BUILD)/bin/meander bench accuracy
	$(BUILD)/bin/meander bench forecast

clean:
	rm -rf $(BUILD) build-asan build-tsan build-fuzz out
