# The two set-up commands of the README. Both install what is missing, configure and build.
BUILD ?= build
# ccache (if installed) hits across clones when paths are made relative to the checkout.
export CCACHE_BASEDIR ?= $(CURDIR)
JOBS ?= 2
OUT ?= out

.PHONY: all deps configure build run test bench clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job: the flagship, Herman & Conway case A (gauss-lobatto-7, Ipopt, default mesh).
run: build
	./$(BUILD)/lobatto solve $(RUN_PROBLEM) --out $(OUT)/$(RUN_NAME)

RUN_PROBLEM ?= lunar-transfer --case A
RUN_NAME ?= lunar-A

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/lobatto bench --out $(OUT)/bench

clean:
	rm -rf $(BUILD) $(OUT)
