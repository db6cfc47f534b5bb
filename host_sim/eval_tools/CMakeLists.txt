# mu_eval: truth CSV and ECU output log in; results table (CSV, Markdown) and plots out.
add_executable(mu_eval mu_eval.cpp)
target_link_libraries(mu_eval PRIVATE mu_sim_eval mu_warnings)
install(TARGETS mu_eval RUNTIME DESTINATION bin)
