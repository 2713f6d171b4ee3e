// Knobs and counters spliced into a build-time copy of stock LIGGGHTS's calc_contact_point
// (math_extra_liggghts_superquadric.cpp) by expose_stock_knobs.sh, so the benchmark can vary stock's
// tolerance and iteration cap and count its Newton iterations without committing LIGGGHTS source.
// Defined in contact_bench.cpp; the defaults are stock's hard-coded values.
#ifndef SQBENCH_STOCK_SOLVER_KNOBS_H
#define SQBENCH_STOCK_SOLVER_KNOBS_H

namespace sqbench {
extern double stockMeritTolerance;       // stock tol1 = 1e-10: converged once max(sin^2, rel(F_i - F_j)^2) < tol1
extern double stockStagnationTolerance;  // stock 1e-3: also "converged" once |res1 - res2| / max(res1, res2) < this
extern int stockIterationCap;            // stock Niter = 100000; reaching it sets the fail flag
extern long stockNewtonIterations;       // incremented once per Newton iteration of calc_contact_point
extern long stockLineSearches;           // golden-section line searches (stock's fallback when Newton does not descend)
}  // namespace sqbench

#endif
