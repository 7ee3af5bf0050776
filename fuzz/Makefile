# Fuzzing, called by the top-level `make test-fuzz` (BUILD, SECONDS and PY are set there):
# builds the libFuzzer targets with clang + ASan + UBSan, runs each for SECONDS from the
# committed seed corpus, then the atheris harness of the loaders. A crash stops the run and
# leaves its input in $(BUILD)/crash-*: add it to regressions/<target>/ with the fix.
BUILD   ?= ../build/fuzz
SECONDS ?= 60
PY      ?= python3
CXX_FUZZ ?= $(shell command -v clang++-14 || command -v clang++)
HERE    := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))
SEED    ?= 1
OPTS    = -max_total_time=$(SECONDS) -seed=$(SEED) -rss_limit_mb=2048 -timeout=10 -print_final_stats=1

.PHONY: build run run-cpp run-loaders

build:
	cmake -S $(HERE) -B $(BUILD) -G Ninja -DCMAKE_CXX_COMPILER=$(CXX_FUZZ) >/dev/null
	cmake --build $(BUILD)

run: run-cpp run-loaders

run-cpp: build
	for t in scan map; do \
	  mkdir -p $(BUILD)/corpus/$$t && \
	  $(BUILD)/fuzz_$$t $(OPTS) -artifact_prefix=$(BUILD)/crash-$$t- \
	      $(BUILD)/corpus/$$t $(HERE)corpus/$$t $(HERE)regressions/$$t || exit 1; \
	done

run-loaders:
	$(PY) -c "import atheris" 2>/dev/null || $(PY) -m pip install --quiet "atheris>=2.3"
	mkdir -p $(BUILD)/corpus/loaders
	$(PY) $(HERE)fuzz_loaders.py $(OPTS) -artifact_prefix=$(BUILD)/crash-loaders- \
	    $(BUILD)/corpus/loaders $(HERE)corpus/loaders $(HERE)regressions/loaders
