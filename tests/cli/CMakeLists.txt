eelab_test(cli_simulate_test simulate_command_test.cpp)
target_link_libraries(cli_simulate_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cli_simulate_test PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>")
add_dependencies(cli_simulate_test eelab)

# serve and optimize as programs beside eelab (cli/sibling_program.hpp): what each links, the
# programs run for `eelab serve` and `eelab optimize`, the error of a missing one.
eelab_test(cli_sibling_program_test sibling_program_test.cpp)
target_compile_definitions(cli_sibling_program_test PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>"
                           EELAB_SERVE_BINARY="$<TARGET_FILE:eelab_serve_program>"
                           EELAB_OPTIMIZE_BINARY="$<TARGET_FILE:eelab_optimize_program>")
add_dependencies(cli_sibling_program_test eelab)

# The PostgreSQL module: eelab without libpq, the module loaded for a postgresql:// URL, the errors
# of a missing or broken one (copies of the binary in a temporary directory).
if(EELAB_POSTGRES)
  eelab_test(cli_postgres_module_test postgres_module_test.cpp)
  target_link_libraries(cli_postgres_module_test PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(cli_postgres_module_test PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>"
                             EELAB_SERVE_BINARY="$<TARGET_FILE:eelab_serve_program>")
  add_dependencies(cli_postgres_module_test eelab)
endif()
