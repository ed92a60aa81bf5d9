# The sweep engine and the paper's studies (sweep/), and the `eelab sweep` / `eelab paper` CLI.
eelab_test(sweep_tests
  axis_test.cpp
  grid_test.cpp
  engine_test.cpp
  row_io_test.cpp
  stats_test.cpp
  paper_grids_test.cpp)
target_link_libraries(sweep_tests PRIVATE eelab_sweep)

# Runs the eelab binary: bad axes give problem documents, resume, and `eelab paper --quick`.
eelab_test(sweep_cli_tests cli_sweep_test.cpp paper_quick_test.cpp)
target_link_libraries(sweep_cli_tests PRIVATE eelab_sweep)
target_compile_definitions(sweep_cli_tests PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>")
add_dependencies(sweep_cli_tests eelab)
