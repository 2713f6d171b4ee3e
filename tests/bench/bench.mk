# Builds build/bench/contact_bench: the add-on kernels (header-only) and stock LIGGGHTS's superquadric
# contact solver, compiled from the unpacked LIGGGHTS tree (never committed). calc_contact_point comes
# from a build-time copy with its tolerances exposed (expose_stock_knobs.sh).
# Invoked by the top-level Makefile: make -f tests/bench/bench.mk SRC_DIR=... OUT_DIR=...
SRC_DIR ?= build/LIGGGHTS-PUBLIC-3.8.0/src
OUT_DIR ?= build/bench
BENCH   := tests/bench
ADDON   := liggghts_src_patch/addon/kernels

CXX      := mpicxx
CPPFLAGS := -DSUPERQUADRIC_ACTIVE_FLAG -DNONSPHERICAL_ACTIVE_FLAG -I$(BENCH) -I$(ADDON) -I$(SRC_DIR) -isystem /usr/include/eigen3
include mk/compile_flags.mk
CXXFLAGS := $(OPT_FLAGS) -ffunction-sections
# -MMD: every object depends on the LIGGGHTS headers it includes. The patches change contact_interface.h
# (SurfacesIntersectData); objects compiled on both sides of that change disagree on its layout, and stock
# then reads its velocities and masses from the wrong offsets (a warm start that changed from run to run).
DEPFLAGS := -MMD -MP
# Stock's helpers that report through LAMMPS_NS::Error are never called here; dropping their sections
# keeps the benchmark free of the rest of LIGGGHTS.
LDFLAGS  := -Wl,--gc-sections
STOCK_FLAGS := -w -include $(BENCH)/stock_solver_knobs.h

STOCK_OBJS := $(OUT_DIR)/stock_contact_solver.o $(OUT_DIR)/superquadric.o $(OUT_DIR)/math_extra_liggghts_nonspherical.o

$(OUT_DIR)/contact_bench: $(OUT_DIR)/contact_bench.o $(STOCK_OBJS)
	$(CXX) $(CXXFLAGS) $(LDFLAGS) -o $@ $^

$(OUT_DIR)/contact_bench.o: $(BENCH)/contact_bench.cpp $(BENCH)/bench.mk $(BENCH)/stock_solver_knobs.h $(wildcard $(ADDON)/superquadric_midway_*.h) | $(OUT_DIR)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -Wall -Wextra -Wno-unused-parameter -Wno-cast-function-type $(DEPFLAGS) -c $< -o $@

$(OUT_DIR)/stock_contact_solver.cpp: $(SRC_DIR)/math_extra_liggghts_superquadric.cpp $(BENCH)/expose_stock_knobs.sh | $(OUT_DIR)
	sh $(BENCH)/expose_stock_knobs.sh $< $@

$(OUT_DIR)/stock_contact_solver.o: $(OUT_DIR)/stock_contact_solver.cpp $(BENCH)/stock_solver_knobs.h $(BENCH)/bench.mk
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(STOCK_FLAGS) $(DEPFLAGS) -c $< -o $@

$(OUT_DIR)/%.o: $(SRC_DIR)/%.cpp $(BENCH)/bench.mk | $(OUT_DIR)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -w $(DEPFLAGS) -c $< -o $@

$(OUT_DIR):
	mkdir -p $@

-include $(wildcard $(OUT_DIR)/*.d)
