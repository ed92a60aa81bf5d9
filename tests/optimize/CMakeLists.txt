# optimize/: the problem file, the evaluator on the sweep engine, the lockstep batcher, the
# Pareto filter, and whole optimizations (NLopt, pagmo2) on small real problems.
eelab_test(optimize_test
  problem_test.cpp
  pareto_test.cpp
  lockstep_batcher_test.cpp
  evaluator_test.cpp
  optimization_test.cpp)
target_link_libraries(optimize_test PRIVATE eelab_optimize)

# `eelab optimize` as a process: exit codes, the problem document of a bad problem, the output.
eelab_test(optimize_cli_test optimize_command_test.cpp)
target_link_libraries(optimize_cli_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(optimize_cli_test PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>")
add_dependencies(optimize_cli_test eelab)
