# optimize/: gait optimisation (issue 16) on the sweep engine: the problem file, the evaluator
# (parallel batches on sweep::run_sweep, cached by request hash), NLopt's global + local search,
# pagmo2's NSGA-II for Pareto fronts. A layer above sweep/, below cli/ and server/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)

add_library(eelab_optimize
  problem.cpp
  result_fields.cpp
  evaluation.cpp
  evaluator.cpp
  penalty.cpp
  lockstep_batcher.cpp
  nlopt_search.cpp
  pareto.cpp
  nsga2_search.cpp
  optimization.cpp)
target_link_libraries(eelab_optimize PUBLIC eelab_sweep PRIVATE PkgConfig::NLOPT_CXX eelab::pagmo Threads::Threads)
