# The two commands of the README. Both install what is missing, configure and build first.
#   make demo   plan the embedded default mission into out/demo
#   make test   run the whole test suite
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all setup configure build demo test bench clean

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

bench: build
	$(BUILD)/bin/meander bench paper
	$(BUILD)/bin/meander bench throughput
	$(BUILD)/bin/meander bench accuracy
	$(BUILD)/bin/meander bench forecast

clean:
	rm -rf $(BUILD) out
