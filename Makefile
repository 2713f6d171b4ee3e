# Superquadric drum DEM on LIGGGHTS 3.8.0.
#   make        set up everything (deps, build/liggghts) and run the main job
#   make test   run every test
# See README.md.
SHELL := /bin/bash
BUILD   := build
LIGGGHTS_ROOT := $(BUILD)/LIGGGHTS-PUBLIC-3.8.0
VENV    := .venv
PYTHON  := $(VENV)/bin/python
NP      ?= 2
JOBS    ?= $(shell nproc)

# Open MPI refuses to run as root unless told; containers and CI run as root.
ifeq ($(shell id -u),0)
export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1
endif

PATCH_FILES := $(shell find liggghts_src_patch -type f)

.PHONY: all deps liggghts liggghts-stock stock-reference demo study repro rebaseline ablation ablation-cost test test-slurm paraview-check lint test-cpp smoke bench-build bench-contact bench-stability bench-timestep clean distclean
all: deps liggghts demo

deps: $(VENV)/.requirements.installed
$(VENV)/.requirements.installed: requirements.txt pyproject.toml mk/deps.sh
	sh mk/deps.sh $(VENV)

$(BUILD)/.fetched: mk/fetch_liggghts.sh
	sh mk/fetch_liggghts.sh $(BUILD)
	touch $@

$(BUILD)/.patched: $(BUILD)/.fetched $(PATCH_FILES)
	sh liggghts_src_patch/apply.sh $(LIGGGHTS_ROOT)
	touch $@

liggghts: deps $(BUILD)/.patched
	@$(MAKE) --no-print-directory -j$(JOBS) -f mk/liggghts.mk \
	  SRC_DIR=$(LIGGGHTS_ROOT)/src OBJ_DIR=$(BUILD)/obj EXE=$(BUILD)/liggghts

# A stock build in build/stock/ (LIGGGHTS 3.8.0 with only the toolchain patches 0001 and 0002, no add-on),
# and the thermo tables of LIGGGHTS's own example decks on it, which tests/liggghts/test_stock_examples.py
# compares with this build's (tests/stock_examples/examples.py).
STOCK_ROOT := $(BUILD)/stock/LIGGGHTS-PUBLIC-3.8.0
liggghts-stock: deps
	sh mk/fetch_liggghts.sh $(BUILD) $(BUILD)/stock
	sh liggghts_src_patch/apply.sh --toolchain-only $(STOCK_ROOT)
	@$(MAKE) --no-print-directory -j$(JOBS) -f mk/liggghts.mk \
	  SRC_DIR=$(STOCK_ROOT)/src OBJ_DIR=$(BUILD)/stock/obj EXE=$(BUILD)/stock/liggghts

stock-reference: liggghts liggghts-stock
	$(PYTHON) tests/stock_examples/examples.py reference $(BUILD)/stock/liggghts

# Lint and format check first (ruff, settings in pyproject.toml); C++ kernel tests (GoogleTest) build
# against the add-on headers only, not LIGGGHTS.
test: lint liggghts test-cpp
	$(PYTHON) -m pytest -q tests

PY_SOURCES := postprocess mk tests
lint: deps
	$(VENV)/bin/ruff check $(PY_SOURCES)
	$(VENV)/bin/ruff format --check $(PY_SOURCES)

test-cpp: deps
	@if [ -f tests/cpp/CMakeLists.txt ]; then \
	  cmake -S tests/cpp -B $(BUILD)/tests-cpp -DCMAKE_BUILD_TYPE=Release >/dev/null && \
	  cmake --build $(BUILD)/tests-cpp -j$(JOBS) && \
	  ctest --test-dir $(BUILD)/tests-cpp --output-on-failure; fi

# The main job: a small drum on NP ranks, then results/demo/{lacey.csv,lacey.png,
# snapshots.png,energy.png,summary.json}. MODEL=addon|stock (sphere needs sigma 1).
MODEL ?= addon
demo: liggghts
	NP=$(NP) MODEL=$(MODEL) PYTHON=$(PYTHON) sh mk/demo.sh results/demo

# The paper's sweeps with stock's laws as a resumable job list; SCALE=demo|paper, NP ranks.
SCALE ?= demo
study: liggghts
	$(PYTHON) mk/study.py run --scale $(SCALE) --np $(NP)

# The paper's claims with its own model (docs/reproduction.md): runs what is not kept in docs/repro/runs,
# niced, NP ranks per job; then rebuilds docs/reproduction.md and docs/repro/ from the kept runs.
repro: liggghts
	nice -n 19 $(PYTHON) -m mk.repro run --np $(NP)
	$(PYTHON) -m mk.repro aggregate

# Ablation and model reduction on the demo drum (mk/ablation.py): runs what is not finished, one np-1 job
# at a time, niced, then aggregates docs/ablation_results.csv, docs/model_reduction_results.csv and
# docs/model_reduction_accuracy_vs_time.png.
ablation: liggghts
	nice -n 10 $(PYTHON) mk/ablation.py run --np 1

# The ablation's speed-ups measured side by side (about 27 min for 19 jobs): each finished job and the reference,
# timed back to back from their mid-rotation checkpoints -> docs/ablation_paired_cost.csv, re-aggregated.
# Run it with nothing else on the machine.
ablation-cost: liggghts
	$(PYTHON) mk/ablation.py cost

# Contact-level benchmarks of the add-on kernels against stock's calc_contact_point (docs/bench/README.md).
# build/bench/contact_bench compiles stock's solver from the unpacked LIGGGHTS tree, never from git.
#   make bench-contact     error against cost  -> docs/bench/contact_pareto.{csv,png}
#   make bench-stability   stability map       -> docs/bench/stability_map.csv, stability_*.png
#   make bench-timestep    largest stable dt / Rayleigh time, collisions and a settling bed, in LIGGGHTS
#                          -> docs/bench/timestep_stability.{csv,png} (docs/bench/timestep_stability.md)
# BENCH_ARGS=--quick runs a smoke-test size; other arguments: python tests/bench/<script>.py --help.
BENCH_ARGS ?=
# (no `deps` prerequisite: it only needs mpicxx and the venv, which `make deps` installs once)
bench-build: $(BUILD)/.patched
	@$(MAKE) --no-print-directory -f tests/bench/bench.mk SRC_DIR=$(LIGGGHTS_ROOT)/src OUT_DIR=$(BUILD)/bench

bench-contact: bench-build
	$(PYTHON) tests/bench/contact_pareto.py $(BENCH_ARGS)

bench-stability: bench-build
	$(PYTHON) tests/bench/stability_map.py $(BENCH_ARGS)

bench-timestep: liggghts
	$(PYTHON) tests/bench/timestep_stability.py $(BENCH_ARGS)

# Gold self-tests (tests/gold/scenes.py): run every scene again, print what moved, rewrite the files.
rebaseline: liggghts
	$(PYTHON) tests/gold/scenes.py rebaseline

# The job arrays run by a real Slurm: a one-node cluster on this machine (mk/slurm_local.sh, root),
# an array of three smoke-scale jobs and a cancelled task resumed (tests/slurm, about 7 minutes).
test-slurm: liggghts
	SQDRUM_SLURM_TEST=1 $(PYTHON) -m pytest -q tests/slurm

# The ParaView series opened by a real ParaView (Debian's pvpython under xvfb-run, tests/paraview, about a
# minute plus the install): ParaView conflicts with the build's libvtk9-dev, so mk/paraview_check.sh
# installs it for the check and puts libvtk9-dev back after it.
paraview-check: liggghts
	sh mk/paraview_check.sh $(PYTHON)

# A stock superquadric collision on NP ranks: proves the build end to end.
smoke: liggghts
	mkdir -p $(BUILD)/smoke
	cd $(BUILD)/smoke && mpirun -np $(NP) ../liggghts -in ../../tests/decks/in.two_particle_collision -log log.liggghts

clean:
	rm -rf $(BUILD)/obj $(BUILD)/liggghts $(BUILD)/.patched $(LIGGGHTS_ROOT) $(BUILD)/.fetched

distclean: clean
	rm -rf $(BUILD) $(VENV) results
