# The two set-up commands of the README. Both install what is missing, configure and build.
BUILD ?= build
# ccache (if installed) hits across clones when paths are made relative to the checkout, and, for
# the builds with debug information (the sanitizer run's RelWithDebInfo), when the working
# directory is left out of the hash: by default ccache hashes it whenever -g is given, so every
# clone compiled the sanitizer build from scratch (15-20 of CI's minutes).
export CCACHE_BASEDIR ?= $(CURDIR)
export CCACHE_NOHASHDIR ?= 1
JOBS ?= 2
OUT ?= out

.PHONY: all deps configure build run test test-sanitize bench robustness clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DLOBATTO_WERROR=ON

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job: the flagship, Herman & Conway case A (gauss-lobatto-7, Ipopt, default mesh).
run: build
	./$(BUILD)/lobatto solve $(RUN_PROBLEM) --out $(OUT)/$(RUN_NAME)

RUN_PROBLEM ?= lunar-transfer --case A
RUN_NAME ?= lunar-A

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# AddressSanitizer + UndefinedBehaviorSanitizer (cmake/Sanitizers.cmake), in its own build tree.
# The slowest suites (minutes under ASan) are left out.
ASAN_BUILD ?= build-asan
SANITIZE_EXCLUDE ?= install_and_example|format|tidy|layers|SwitchRadius|Table1|TranscriptionsAgree|RadauReaches|Refine.Lunar|Solvers

# Built for generic x86-64: GCC 12's AddressSanitizer build with -march=native (AVX-512) crashes
# in plain test code (a std::vector built from a braced list of doubles in test_fuzz_inputs).
test-sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLOBATTO_SANITIZE=ON -DLOBATTO_NATIVE=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -E '$(SANITIZE_EXCLUDE)'

bench: build
	./$(BUILD)/lobatto bench --out $(OUT)/bench

# The lunar robustness sweep of docs/sweeps.md: 180 points, each refined until verified, about
# 5.5 minutes with 2 jobs; resumable (rerun to finish an interrupted one). Then its report and
# figures (scripts/robustness-report.py). "-": the report is written whatever the sweep's exit code.
# gamma0 last: ties between equally near warm starts go to the earlier point in grid order, so
# a point continues from a neighbour of the same thrust level (a small change) when it can.
ROBUSTNESS_GRID ?= --grid isp=2000,3000,5000,7500,10000 --grid final_radius=1.5,2,3,5 \
  --grid initial_inclination=0,28.5,51.6 --grid gamma0=5e-5,1e-4,2e-4
robustness: build
	-./$(BUILD)/lobatto sweep lunar-transfer --case A $(ROBUSTNESS_GRID) --refine 1e-6 --refine-passes 4 \
	  --solver-option max_cpu_time=120 --jobs $(JOBS) --out $(OUT)/robustness
	python3 scripts/robustness-report.py $(OUT)/robustness $(OUT)/robustness/report

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(OUT)
