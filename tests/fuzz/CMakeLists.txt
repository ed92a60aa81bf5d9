# libFuzzer targets (EELAB_FUZZ=ON, clang): scripts/fuzz.sh builds and runs them; seed corpora in
# tests/fuzz/corpus/<target>/, saved crashes in tests/fuzz/regressions/<target>/.
function(eelab_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
endfunction()

eelab_fuzzer(run_request_fuzz run_request_fuzz.cpp)
target_link_libraries(run_request_fuzz PRIVATE eelab_api)

eelab_fuzzer(sweep_fuzz sweep_fuzz.cpp)
target_link_libraries(sweep_fuzz PRIVATE eelab_sweep)

eelab_fuzzer(codec_fuzz codec_fuzz.cpp)
target_link_libraries(codec_fuzz PRIVATE eelab_db eelab::sqlite3)

eelab_fuzzer(http_fuzz http_fuzz.cpp)
target_link_libraries(http_fuzz PRIVATE eelab_server)
target_compile_definitions(http_fuzz PRIVATE EELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

eelab_fuzzer(ws_message_fuzz ws_message_fuzz.cpp)
target_link_libraries(ws_message_fuzz PRIVATE eelab_server)

eelab_fuzzer(documents_fuzz documents_fuzz.cpp)
target_link_libraries(documents_fuzz PRIVATE eelab_optimize eelab_sweep)
