# ukiyane — user-facing targets.  Everything builds into build/.
#
#   make demo                                  the seed floating-roof scene, end to end
#   make test                                  build and run the test suite
#   make run SCENE=scenes/x.yaml OUT=out/x     mesh -> solve -> post for one scene
#   make mesh SCENE=... OUT=...                only the mesh stage (and its VTK view)
#   make study STUDY=studies/x.yaml OUT=out/x  every case of a study (ukiyane-study run, local
#                                              backend, -j JOBS) -> OUT/study.csv and plots
#   make full-scale                            the full-size single-deck tank under the long-period
#                                              record -> out/full-scale (the linear roof, minutes)
#   make bench / make accuracy                 measurements written to docs/
#   make deps                                  install missing Debian packages only
#   make build                                 configure and build into build/ (BUILD=...)
#   make help                                  this list
#
# Stages are file targets: re-running does only the stages whose inputs changed.

BUILD      ?= build
BUILD_TYPE ?= RelWithDebInfo
CMAKE_ARGS ?=
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
BIN        := $(BUILD)/bin
SCENE      ?= scenes/seed-floating-roof.yaml
OUT        ?= out/$(basename $(notdir $(SCENE)))

MESH_BIN  := $(BIN)/ukiyane-mesh
SOLVE_BIN := $(BIN)/ukiyane-solve
POST_BIN  := $(BIN)/ukiyane-post

.PHONY: all deps build help test demo run mesh study full-scale bench accuracy clean FORCE

all: build

# the header above, without its comment marks
help:
	@sed -n '2,/^$$/{/^$$/d;s/^# \{0,1\}//;p}' $(firstword $(MAKEFILE_LIST))

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The demo: the thesis's two scenes end to end.  The linear-theory check
# (wave heights against theory: CSV, PNG, VTK series), then the floating roof
# coupled with the liquid (profiles and the right-end particle's displacement,
# the thesis's Figs. 7 and 8, plus VTK series of surface and particles); then
# each scene's summary (peaks, freeboard, T1, spectra, code estimates, loads).
demo: build
	$(MAKE) --no-print-directory run SCENE=scenes/seed-validation.yaml OUT=out/seed-validation
	$(MAKE) --no-print-directory run SCENE=scenes/seed-floating-roof.yaml OUT=out/seed-floating-roof
	@for d in out/seed-validation out/seed-floating-roof; do echo; cat $$d/summary.md; done
	@echo
	@echo "demo: the summaries above are out/*/summary.md (and summary.json); see"
	@echo "      out/seed-validation/wave_heights.png, out/seed-floating-roof/profiles.png and"
	@echo "      roof_displacement.png; open out/*/vtk/*.vtk.series in ParaView"

# The full-size tank (issue 14): a Tomakomai-class tank, R = 21.35 m, liquid
# 18 m deep, with a single-deck roof of 8585 particles, under the synthetic
# long-period record scenes/records/long-period-150s.csv.  roof.model auto
# runs it with the linear roof (minutes); with the EDEM (a steel roof's
# 2e-6 s step) it takes days.  The roofless twin, scenes/full-scale-no-roof.yaml,
# runs in seconds (make run SCENE=...).
full-scale: build
	$(MAKE) --no-print-directory run SCENE=scenes/full-scale-single-deck.yaml OUT=out/full-scale

# ---- the pipeline ---------------------------------------------------------
# The binaries are order-only prerequisites: `make build` runs first, and a
# rebuilt program does not by itself redo finished stages.

$(OUT)/mesh.h5: $(SCENE) | build
	@mkdir -p $(OUT)
	$(MESH_BIN) $(SCENE) -o $@ --depfile $(OUT)/mesh.d

$(OUT)/vtk/mesh.vtk: $(OUT)/mesh.h5 | build
	$(POST_BIN) $< --vtk $(OUT)/vtk

$(OUT)/results.h5: $(OUT)/mesh.h5 | build
	$(SOLVE_BIN) run $< -o $@

$(OUT)/post.done: $(OUT)/results.h5 | build
	$(POST_BIN) $< --out $(OUT) --vtk $(OUT)/vtk
	@touch $@

# files the scene refers to (.geo shapes, excitation tables), written by the mesher
-include $(OUT)/mesh.d

mesh: $(OUT)/mesh.h5 $(OUT)/vtk/mesh.vtk

run: mesh $(OUT)/post.done

# A study (docs/studies.md): its cases' mesh -> solve -> post chains, make -j $(JOBS);
# re-running redoes only the cases that are not done.
STUDY ?= studies/tank-farm.yaml
study: build
	$(BIN)/ukiyane-study run $(STUDY) -o $(if $(filter command line,$(origin OUT)),$(OUT),out/$(basename $(notdir $(STUDY)))) -j $(JOBS)

bench: build
	cmake --build $(BUILD) -j $(JOBS) --target bench
	bash bench/run.sh $(BUILD)
	$(BUILD)/bin/bench_edem $(BUILD)/performance-edem.md
	{ echo; cat $(BUILD)/performance-edem.md; } >> docs/performance.md
	@echo "appended the EDEM throughput to docs/performance.md"
	bash bench/couple/linear.sh $(BUILD) docs/linear-roof.md
	bash bench/files/sizes.sh $(BUILD) docs/file-sizes.md
	bash bench/study/jobs.sh $(BUILD) docs/studies.md

accuracy: build
	cmake --build $(BUILD) -j $(JOBS) --target accuracy
	bash bench/sloshing/accuracy.sh $(BUILD)
	bash bench/nonlinear/accuracy.sh $(BUILD)
	bash bench/couple/accuracy.sh $(BUILD)
	bash bench/accuracy.sh $(BUILD)
	bash bench/summary/accuracy.sh $(BUILD)

clean:
	rm -rf $(BUILD) out
