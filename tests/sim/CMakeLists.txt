# Unit tests of sim/ (integrators, robot systems, run driver): one file per source concept.
eelab_test(sim_test
  integrator_test.cpp
  radau_integrator_test.cpp
  shifted_lu_test.cpp
  snake_system_test.cpp
  rov_system_test.cpp
  simulate_test.cpp
  dense_maxima_test.cpp
  run_spec_test.cpp
  snake_system_formulation_test.cpp
  mission_test.cpp)
target_link_libraries(sim_test PRIVATE eelab_sim)

# The allocation test replaces the global allocation functions (operator new/delete and malloc),
# which is process-wide, so it gets an executable of its own. AddressSanitizer intercepts malloc
# itself and the two cannot coexist, so the sanitizer build (.ci/run) leaves it out; the plain
# build (scripts/test.sh) runs it.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  eelab_test(sim_rhs_allocation_test rhs_allocation_test.cpp)
  target_link_libraries(sim_rhs_allocation_test PRIVATE eelab_sim)
  eelab_test(sim_radau_allocation_test radau_allocation_test.cpp)
  target_link_libraries(sim_radau_allocation_test PRIVATE eelab_sim)
endif()
