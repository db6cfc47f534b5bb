# The robustness suite (label robust): the mutation fuzzer through the whole ECU (mutation_fuzz.py).
# robust.mutation_fuzz: 300 random mutations over seven truth-carrying scenarios (default seed).
# robust.mutation_fuzz_regression: the seed and set in which the fuzzer first found a wrong Valid (a held
# Converging estimate that settled into Valid at standstill after a lost rear-wheel frame in a braked turn).
# robust.fault_catalogue: the named outages and content faults of fault_catalogue.py in every scenario of
# the fuzzer and the paper's straight braking.
# Under the sanitizers a replay runs about 20 times slower (a 96 s log takes 18 s): there the fuzzer takes
# 20 mutations of the three short scenarios, so the sanitizers see every mutation kind within the CI budget.
if(TARGET mu_sim AND TARGET mu_ecu AND TARGET mu_eval)
  set(library ${PROJECT_SOURCE_DIR}/host_sim/scenario/library)
  set(tools --mu-sim $<TARGET_FILE:mu_sim> --mu-ecu $<TARGET_FILE:mu_ecu> --mu-eval $<TARGET_FILE:mu_eval>)
  set(short_scenarios
      --scenario ${library}/paper_straight_35kph.json --scenario ${library}/iso21994_abs_braking.json
      --scenario ${library}/iso7401_step_steer.json)
  set(six_scenarios ${short_scenarios} --scenario ${library}/paper_half_circle_33m.json
                    --scenario ${library}/iso7975_braking_in_turn.json --scenario ${library}/iso4138_steady_circle.json)
  if(MU_SANITIZE)
    add_test(NAME robust.mutation_fuzz
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mutation_fuzz.py ${tools} ${short_scenarios}
                     --cases 20 --case-timeout 300 --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    add_test(NAME robust.fault_catalogue
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/fault_catalogue.py ${tools} ${short_scenarios}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/catalogue)
    set_tests_properties(robust.mutation_fuzz robust.fault_catalogue PROPERTIES TIMEOUT 900 LABELS robust)
  else()
    add_test(NAME robust.mutation_fuzz
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mutation_fuzz.py ${tools} ${six_scenarios}
                     --scenario ${library}/mu_step_dry_wet_snow_ice.json --cases 300
                     --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
    add_test(NAME robust.mutation_fuzz_regression
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mutation_fuzz.py ${tools} ${six_scenarios}
                     --cases 80 --seed 7 --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_regression)
    add_test(NAME robust.fault_catalogue
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/fault_catalogue.py ${tools} ${six_scenarios}
                     --scenario ${library}/paper_straight_braking.json --work ${CMAKE_CURRENT_BINARY_DIR}/catalogue)
    set_tests_properties(robust.mutation_fuzz robust.mutation_fuzz_regression robust.fault_catalogue
                         PROPERTIES TIMEOUT 900 LABELS robust)
  endif()
endif()
