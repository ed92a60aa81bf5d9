eelab_test(cli_simulate_test simulate_command_test.cpp)
target_link_libraries(cli_simulate_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cli_simulate_test PRIVATE EELAB_BINARY="$<TARGET_FILE:eelab>")
add_dependencies(cli_simulate_test eelab)
