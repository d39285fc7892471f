# The two commands of the quick start:
#   make demo   install what is missing, build, render a painterly turntable of the built-in scene to out/demo/
#   make test   install what is missing, build, run the whole ctest suite
#   make package   install what is missing, build, write the Debian package build/pbpr_VERSION_ARCH.deb
# Other targets: deps, configure, build, clean, and the instrumented trees
# (docs/testing.md):
#   make sanitize   ASan + UBSan tree in build-asan/, the whole suite in it
#   make tsan       TSan tree in build-tsan/, the tests that use threads
#   make fuzz       libFuzzer targets in build-fuzz/ (clang), each run FUZZ_SECONDS

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
PBPR_BATCH := $(BUILD_DIR)/batch/pbpr-batch

SANITIZE_DIR ?= build-asan
TSAN_DIR ?= build-tsan
FUZZ_DIR ?= build-fuzz
# Extra ctest arguments for the instrumented trees (e.g. -R io).
SANITIZE_CTEST_ARGS ?=
# The tests that start threads of ours: builtin:scene and builtin:dense's
# workers (unit), the anchors' frames (painterly), the level of detail
# (scale), pbpr-batch's progress watcher (turntable), the viewer's loader,
# the front door's calls from several threads, the streamed cloud's node loaders,
# the LAZ reader's chunk decoders, the COPC writer's node encoders, and an
# E57 file's scans decoded on several threads at once.
TSAN_TESTS ?= ^(unit|painterly|scale|turntable|viewer|front_door|stream|laz|copc|e57_file)$$
TSAN_TARGETS ?= pbpr_unit_tests pbpr_painterly_tests pbpr_scale_tests pbpr_turntable_tests \
  pbpr_front_door_tests pbpr_viewer_tests pbpr_stream_tests pbpr_laz_tests pbpr_copc_tests \
  pbpr-batch pbpr-viewer
FUZZ_SECONDS ?= 60
FUZZ_JOBS ?= 1

.PHONY: all deps configure build demo test package clean sanitize tsan fuzz

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@mkdir -p out/demo
	@start=$$(date +%s); \
	$(PBPR_BATCH) turntable builtin:scene -o out/demo --frames 36 --width 512 --height 512 \
	  --contact-sheet out/demo/contact-sheet.png --video out/demo/turntable.mp4 && \
	echo "demo: 36 painterly frames in $(CURDIR)/out/demo (frame_0000.png ...), contact sheet" \
	     "$(CURDIR)/out/demo/contact-sheet.png, video $(CURDIR)/out/demo/turntable.mp4," \
	     "in $$(( $$(date +%s) - start )) s"

test: build
	@$(PBPR_BATCH) gl-info || true
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

package: build
	@cmake --build $(BUILD_DIR) --target package
	@ls -l $(BUILD_DIR)/*.deb

# RelWithDebInfo: -O2 keeps the suite's time within CI's budget; line
# tables (-g1, cmake/PbprSanitizers.cmake) give the reports their lines. The Python module is instrumented too; its tests
# run python3 with the ASan runtime preloaded (cmake/PbprSanitizers.cmake).
sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBPR_SANITIZE=address \
	  $(CMAKE_ARGS)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ctest --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

tsan: deps
	@cmake -S . -B $(TSAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBPR_SANITIZE=thread $(CMAKE_ARGS)
	@cmake --build $(TSAN_DIR) -j $(JOBS) --target $(TSAN_TARGETS)
	@cd $(TSAN_DIR) && ctest --output-on-failure -j $(JOBS) -R '$(TSAN_TESTS)' $(SANITIZE_CTEST_ARGS)

# Only what the targets need is built: the library and fuzz/.
fuzz:
	@bash scripts/install-deps.sh build fuzz
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBPR_FUZZ=ON -DPBPR_BUILD_TESTS=OFF \
	  -DPBPR_BUILD_VIEWER=OFF $(CMAKE_ARGS)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target pbpr_fuzzers pbpr_fuzz_corpora
	@bash scripts/run-fuzzers.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_JOBS)

clean:
	@rm -rf $(BUILD_DIR) out
