# sweep/: the parallel sweep engine (axes, grids, thread pool, CSV/JSON Lines rows, resume)
# and the paper's studies with their report (`eelab sweep`, `eelab paper`).

# data/paper_grids.json is built in, so `eelab paper` runs anywhere; editing it re-runs CMake.
set(EELAB_PAPER_GRIDS_FILE ${CMAKE_SOURCE_DIR}/data/paper_grids.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${EELAB_PAPER_GRIDS_FILE})
file(READ ${EELAB_PAPER_GRIDS_FILE} EELAB_PAPER_GRIDS_JSON)
configure_file(paper_grids_builtin.cpp.in ${CMAKE_BINARY_DIR}/generated/paper_grids_builtin.cpp @ONLY)

add_library(eelab_sweep
  axis.cpp
  grid.cpp
  engine.cpp
  row_io.cpp
  progress_text.cpp
  stats.cpp
  paper.cpp
  paper_findings_rov.cpp
  paper_findings_snake.cpp
  paper_findings_claims.cpp
  paper_report_format.cpp
  paper_report_markdown.cpp
  paper_report_markdown_claims.cpp
  paper_report_json.cpp
  ${CMAKE_BINARY_DIR}/generated/paper_grids_builtin.cpp)
target_link_libraries(eelab_sweep PUBLIC eelab_api Threads::Threads)
