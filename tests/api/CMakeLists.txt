eelab_test(api_test csv_test.cpp run_request_json_test.cpp run_result_json_test.cpp field_path_test.cpp problem_test.cpp json_text_test.cpp json_writer_test.cpp input_file_test.cpp)
target_link_libraries(api_test PRIVATE eelab_api)
