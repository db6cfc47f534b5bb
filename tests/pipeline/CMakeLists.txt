# mu_sim -> mu_ecu --replay -> mu_eval on every library scenario, with accuracy bounds (check_pipeline.py).
if(TARGET mu_sim AND TARGET mu_ecu AND TARGET mu_eval)
  add_test(NAME pipeline.every_scenario
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_pipeline.py
                   --mu-sim $<TARGET_FILE:mu_sim> --mu-ecu $<TARGET_FILE:mu_ecu> --mu-eval $<TARGET_FILE:mu_eval>
                   --scenarios ${PROJECT_SOURCE_DIR}/host_sim/scenario/library --work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(pipeline.every_scenario PROPERTIES TIMEOUT 1800)
endif()
