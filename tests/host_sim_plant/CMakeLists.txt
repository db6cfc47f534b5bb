mu_add_gtest(host_sim_plant_tests
  SOURCES plant_dynamics_test.cpp tyre_road_test.cpp driver_test.cpp cars_test.cpp
  LIBS mu_plant)
