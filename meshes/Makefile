# Regenerate the committed drum meshes (run from the repository root):
#     make -C meshes          # (re)build meshes whose recipe or generator changed
#     make -C meshes -B       # force regeneration of all of them
#     make -C meshes check    # verify the committed files without rewriting them
# Every recipe runs make_drum.py --check, so a bad mesh fails the build.
# Output is deterministic (ASCII, no timestamps): regenerating changes no bytes.
PYTHON ?= ../.venv/bin/python
GEN    := $(PYTHON) make_drum.py --format ascii --check

MESHES := drum_D200_L20.stl drum_D200_L50_shell.stl drum_D100_L20_shell.stl

# name                        D [m]  L [m]  N    caps
ARGS_drum_D200_L20         := -D 0.2  -L 0.02  --segments 96 --caps both
ARGS_drum_D200_L50_shell   := -D 0.2  -L 0.05  --segments 96 --caps none
ARGS_drum_D100_L20_shell   := -D 0.1  -L 0.02  --segments 96 --caps none

.PHONY: all check
all: $(MESHES)

$(MESHES): %.stl: make_drum.py Makefile
	$(GEN) $(ARGS_$*) -o $@

# Regenerate into a temporary directory (with --check) and compare byte for byte.
check:
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	$(foreach m,$(basename $(MESHES)),\
	  $(GEN) $(ARGS_$(m)) -o "$$tmp/$(m).stl" >/dev/null; \
	  cmp "$$tmp/$(m).stl" $(m).stl; echo "$(m).stl: valid and up to date";)
