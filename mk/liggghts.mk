# Compile LIGGGHTS 3.8.0 (already fetched and patched) with our own rules:
# Open MPI's mpicxx, superquadric support, VTK 9 output. Makefile.auto does not
# work with GNU make 4.3 and VTK 9, so it is not used.
# Invoked by the top-level Makefile: make -f mk/liggghts.mk SRC_DIR=... OBJ_DIR=... EXE=...
SRC_DIR ?= build/LIGGGHTS-PUBLIC-3.8.0/src
OBJ_DIR ?= build/obj
EXE     ?= build/liggghts

VTK_INC  ?= $(firstword $(wildcard /usr/include/vtk-9*))
VTK_LIBDIR ?= /usr/lib/$(shell gcc -print-multiarch)
# every VTK 9 library except the language bindings; --as-needed keeps only the used ones
VTK_LIBS := $(patsubst lib%.so,-l%,$(notdir $(filter-out %Python%.so %Java%.so %Tcl%.so %Qt%.so,\
              $(wildcard $(VTK_LIBDIR)/libvtk*-9*.so))))

CXX      := $(if $(shell command -v ccache),ccache mpicxx,mpicxx)
CPPFLAGS := -DSUPERQUADRIC_ACTIVE_FLAG -DNONSPHERICAL_ACTIVE_FLAG -DLAMMPS_VTK -DLAMMPS_GZIP -DLAMMPS_JPEG \
            -I$(SRC_DIR) -isystem $(VTK_INC) -isystem /usr/include/eigen3
include mk/compile_flags.mk
CXXFLAGS ?= $(OPT_FLAGS) -fPIC -w
LDFLAGS  ?= -O3 -fPIC -Wl,--as-needed
LDLIBS   := $(VTK_LIBS) -ljpeg -lz

# The objects depend on the flags they were compiled with: a change of flags rebuilds them.
FLAGS_STAMP := $(OBJ_DIR)/compile_flags.txt
COMPILE_FLAGS := $(CPPFLAGS) $(CXXFLAGS)
$(shell mkdir -p $(OBJ_DIR) && (echo '$(COMPILE_FLAGS)' | cmp -s - $(FLAGS_STAMP) || echo '$(COMPILE_FLAGS)' > $(FLAGS_STAMP)))

SRCS := $(wildcard $(SRC_DIR)/*.cpp)
OBJS := $(patsubst $(SRC_DIR)/%.cpp,$(OBJ_DIR)/%.o,$(SRCS))

$(EXE): $(OBJS)
	@echo "  LINK $@"
	@$(CXX) $(LDFLAGS) -o $@ $(OBJS) $(LDLIBS)

$(OBJ_DIR)/%.o: $(SRC_DIR)/%.cpp $(FLAGS_STAMP) | $(OBJ_DIR)
	@echo "  CXX  $(notdir $<)"
	@$(CXX) $(CPPFLAGS) $(CXXFLAGS) -MMD -MP -c $< -o $@

$(OBJ_DIR):
	@mkdir -p $@

-include $(OBJS:.o=.d)
