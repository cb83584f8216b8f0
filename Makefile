# Entry points: `make demo` and `make test` are the two commands of the README.
# Everything comes from Debian 12 packages; nothing is downloaded by the build.

BUILD_DIR ?= build
JOBS ?= 2
SONAR := $(BUILD_DIR)/bin/sonar

DEB_PACKAGES := build-essential cmake pkg-config \
  libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev \
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev \
  libembree-dev zlib1g-dev libtorch-dev libopenblas0-openmp libgtest-dev libgmock-dev \
  libcpp-httplib-dev chromium openmpi-bin libopenmpi-dev \
  clang-14 libfuzzer-14-dev \
  python3-dev pybind11-dev python3-numpy python3-pytest python3-pil

.PHONY: deps build test demo clean format check-sanitize fuzz

deps:
	@bash scripts/install-deps.sh $(DEB_PACKAGES)

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

# Hardening (docs/hardening.md): ASan + UBSan unit suite and TSan threaded tests; libFuzzer.
check-sanitize: deps
	JOBS=$(JOBS) bash scripts/check-sanitize.sh

FUZZ_SECONDS ?= 60
fuzz: deps
	JOBS=$(JOBS) FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh

demo: build
	$(SONAR) demo --out demo

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan fuzz-out
