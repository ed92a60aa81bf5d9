# Unit tests of models/ (pure numerics): one file per source concept.
eelab_test(models_test
  gait_test.cpp
  snake_model_test.cpp
  snake_newton_euler_test.cpp
  snake_articulated_test.cpp
  rov_model_test.cpp)
target_link_libraries(models_test PRIVATE eelab_models)

# The allocation test replaces the global allocation functions (counting_allocator.hpp), which is
# process-wide, so it gets an executable of its own; AddressSanitizer intercepts malloc itself, so
# sanitizer builds leave it out (as tests/sim does with sim_rhs_allocation_test).
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  eelab_test(models_allocation_test snake_articulated_allocation_test.cpp)
  target_link_libraries(models_allocation_test PRIVATE eelab_models)
endif()
