mu_add_gtest(vehicle_tests
  SOURCES test_vehicle_model.cpp test_wheel_kinematics.cpp test_motion_estimator.cpp test_input_guard.cpp
  LIBS mu_estimator)
