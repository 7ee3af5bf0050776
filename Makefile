# Two commands on a fresh clone:  make demo   and   make test.
# Everything lives in .venv; the C++ build tree is build/dev (shared by the Python extension
# and the GoogleTest suite). An editable install rebuilds the extension when C++ changes.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
BUILD  := build/dev
STAMP  := $(VENV)/.installed
DEMO_OUT ?= results/demo

CPP_SOURCES := $(shell find cpp python/bindings bench fuzz -name '*.cpp' -o -name '*.hpp' 2>/dev/null)
PY_SOURCES  := python tests bench docs fuzz

.PHONY: all demo test install test-cpp test-python lint format bench clean \
        test-sanitize test-fuzz bench-soak

all: test

$(STAMP): pyproject.toml CMakeLists.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet "scikit-build-core>=0.10" "nanobind>=2.4"
	$(PY) -m pip install --quiet --no-build-isolation -e ".[test]" \
	    -Cbuild-dir=$(BUILD) -Ceditable.rebuild=true -Ceditable.verbose=false \
	    -Ccmake.define.UNDERGROWTH_BUILD_TESTS=ON
	touch $@

install: $(STAMP)

demo: install
	$(VENV)/bin/undergrowth demo --output $(DEMO_OUT)

test: install lint test-cpp test-python

test-cpp: install
	cmake --build $(BUILD)
	ctest --test-dir $(BUILD) --output-on-failure

test-python: install
	$(PY) -m pytest -q

lint: install
	$(VENV)/bin/ruff check $(PY_SOURCES)
	$(VENV)/bin/ruff format --check $(PY_SOURCES)
	$(VENV)/bin/clang-format --dry-run --Werror $(CPP_SOURCES)

format: install
	$(VENV)/bin/ruff check --fix $(PY_SOURCES)
	$(VENV)/bin/ruff format $(PY_SOURCES)
	$(VENV)/bin/clang-format -i $(CPP_SOURCES)

bench: install
	$(PY) bench/bench_scan.py

# The C++ tests (and the fuzz corpus replay) under AddressSanitizer + UBSan, any error fatal.
ASAN_BUILD := build/asan
test-sanitize:
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DUNDERGROWTH_BUILD_TESTS=ON -DUNDERGROWTH_BUILD_PYTHON=OFF -DUNDERGROWTH_SANITIZE=ON
	cmake --build $(ASAN_BUILD)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    ctest --test-dir $(ASAN_BUILD) --output-on-failure -j2

# libFuzzer (clang) on the scan analysis and the map update, atheris on the loaders; about a
# minute each (FUZZ_SECONDS). Longer runs: docs/reliability.md.
FUZZ_SECONDS ?= 60
FUZZ_SEED ?= 1
FUZZ_BUILD := build/fuzz
test-fuzz: install
	$(MAKE) -C fuzz BUILD=$(abspath $(FUZZ_BUILD)) SECONDS=$(FUZZ_SECONDS) SEED=$(FUZZ_SEED) \
	    PY=$(abspath $(PY)) run

# 10,000 simulated frames: memory, NaN and per-frame time over a long run (prints figures).
SOAK_FRAMES ?= 10000
bench-soak: install
	$(PY) bench/bench_soak.py --frames $(SOAK_FRAMES)

clean:
	rm -rf build $(VENV) results
