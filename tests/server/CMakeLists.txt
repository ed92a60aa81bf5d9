eelab_test(server_test router_test.cpp static_files_test.cpp auth_test.cpp origin_check_test.cpp run_manager_test.cpp live_session_test.cpp sweep_results_test.cpp run_export_test.cpp run_summary_test.cpp metrics_test.cpp)
target_link_libraries(server_test PRIVATE eelab_server)
