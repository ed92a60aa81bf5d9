# Unit tests of models/ (pure numerics): one file per source concept.
eelab_test(models_test
  gait_test.cpp
  snake_model_test.cpp
  snake_newton_euler_test.cpp
  snake_articulated_test.cpp
  rov_model_test.cpp)
target_link_libraries(models_test PRIVATE eelab_models)
