#!/bin/sh
# Writes a copy of stock's math_extra_liggghts_superquadric.cpp whose calc_contact_point reads its
# tolerances and iteration cap from sqbench:: variables and counts its iterations (stock_solver_knobs.h).
# Every edit must match exactly once, so a different LIGGGHTS source stops the build instead of
# benchmarking something else.
# Usage: expose_stock_knobs.sh SRC/math_extra_liggghts_superquadric.cpp OUT.cpp
set -eu
src=$1
out=$2
replace() {  # replace FIXED_STRING REPLACEMENT
  count=$(grep -cF -- "$1" "$out.tmp" || true)
  if [ "$count" != 1 ]; then
    echo "expose_stock_knobs.sh: '$1' found $count times in $src (expected once)" >&2
    rm -f "$out.tmp"
    exit 1
  fi
  FROM=$1 TO=$2 perl -0pi -e 's/\Q$ENV{FROM}\E/$ENV{TO}/' "$out.tmp"
}
mkdir -p "$(dirname "$out")"
cp "$src" "$out.tmp"
replace 'const double tol1 = 1e-10; //tolerance' 'const double tol1 = sqbench::stockMeritTolerance;'
replace 'const int Niter = 100000;' 'const int Niter = sqbench::stockIterationCap;'
replace 'if(fabs(res1-res2)/std::max(res1, res2) < 1e-3)' 'if(fabs(res1-res2)/std::max(res1, res2) < sqbench::stockStagnationTolerance)'
replace 'for(int iter = 0; iter < Niter; iter++) {' 'for(int iter = 0; iter < Niter; iter++) { ++sqbench::stockNewtonIterations;'
replace '} else { //make the steepest descent of the residual' '} else { ++sqbench::stockLineSearches; //make the steepest descent of the residual'
mv "$out.tmp" "$out"
