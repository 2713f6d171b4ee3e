# The compile flags of build/liggghts, shared by the contact benchmark (tests/bench/bench.mk) so that both
# solvers run there as they do in the engine.
# -O3 and the build machine's instruction set make the add-on's drum 1.10-1.12x faster than -O2
# (docs/bench/README.md, *Compiler flags*). Without contracted multiply-adds the results are the same to
# the last digit (the gold self-tests). No AVX-512: valgrind 3.19, which the tests run the engine under,
# cannot decode it (it would add up to 9 % in the sigma 3 drum). A cluster whose login node differs from
# its compute nodes builds with ARCH_FLAGS set for the compute nodes (docs/cluster.md).
ARCH_FLAGS ?= -march=native -mno-avx512f
OPT_FLAGS := -O3 $(ARCH_FLAGS) -ffp-contract=off -std=c++17
