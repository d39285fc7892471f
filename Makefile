# The two commands of the quick start:
#   make demo   install what is missing, build, render a painterly turntable of the built-in scene to out/demo/
#   make test   install what is missing, build, run the whole ctest suite
#   make package install what is missing, build, write the Debian package build/pbpr_VERSION_ARCH.deb
# Other targets: deps, configure, build, clean.

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
PBPR_BATCH := $(BUILD_DIR)/batch/pbpr-batch

.PHONY: all deps configure build demo test package clean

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

clean:
	@rm -rf $(BUILD_DIR) out
