# Host tools of the simulator.

# mu_sim: scenario file in; candump log, truth CSV and fault CSV out.
add_executable(mu_sim mu_sim.cpp)
target_link_libraries(mu_sim PRIVATE mu_sim_scenario mu_canlog_stdio mu_warnings)
install(TARGETS mu_sim RUNTIME DESTINATION bin)
