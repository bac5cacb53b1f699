# The two commands of the README: `make demo` and `make test`. Both install
# missing Debian packages first, then configure and build in build/.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps test-deps configure build test demo default-models pretrained-myo bench docs clean

all: build

deps:
	@scripts/install-deps.sh

# The tests also open the report in a real browser (Chromium).
test-deps:
	@scripts/install-deps.sh --browser

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: test-deps build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	@if [ -n "$(MIDHMI_CI)" ]; then scripts/ci-sanitizers.sh 10; fi

# A new simulated subject decoded with the shipped default model: a results
# table on stdout and demo-report/index.html. Builds the CLI and what it
# links, nothing else (no tests, benchmarks or examples).
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target midhmi_cli
	@$(BUILD)/midhmi demo --out demo-report

# Rebuilds models/default-*.safetensors bit for bit (docs/models.md).
default-models: configure
	@cmake --build $(BUILD) -j $(JOBS) --target midhmi_cli
	scripts/train-default-models.sh $(BUILD) models

# The API reference (Doxygen) of the public headers: $(BUILD)/docs/html/index.html.
docs: deps
	@scripts/api-docs.sh $(BUILD)/docs

# Pre-trained MYO gesture models from the Myo Armband Dataset's pre-training
# group, bit for bit (docs/training.md). Never committed: the data are GPL-3.0.
PRETRAINED ?= $(BUILD)/pretrained
pretrained-myo: build
	scripts/pretrain-myo.sh $(BUILD) $(PRETRAINED)

bench: build
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

.PHONY: fuzz
fuzz: ; scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD)
