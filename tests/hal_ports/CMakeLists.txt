# HAL port tests (replay, loopback, slcan, SocketCAN) and the host ECU's command line. Test names start with
# "hal.", so `ctest -R '^hal\.'` selects this area.

mu_add_gtest(hal_replay_test
  SOURCES test_replay_port.cpp
  LIBS mu_hal_replay)

mu_add_gtest(hal_slcan_test
  SOURCES test_slcan.cpp test_slcan_port.cpp
  LIBS mu_hal_slcan)

mu_add_gtest(hal_loopback_test
  SOURCES test_loopback_port.cpp test_can_error_frame.cpp
  LIBS mu_hal_loopback mu_hal_replay)

if(TARGET mu_hal_socketcan)
  mu_add_gtest(hal_socketcan_test
    SOURCES test_socketcan.cpp
    LIBS mu_hal_socketcan)

  # Needs AF_CAN and a vcan interface: reports SKIPPED (exit 77) with the reason where they are missing.
  add_executable(hal_socketcan_live_test test_socketcan_live.cpp)
  target_link_libraries(hal_socketcan_live_test PRIVATE mu_hal_socketcan GTest::gtest mu_warnings)
  add_test(NAME hal.socketcan_live_vcan COMMAND hal_socketcan_live_test)
  set_tests_properties(hal.socketcan_live_vcan PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()

# mu_ecu: its shell in-process, the offline pipeline on a simulator log, and the executable's exit paths.
if(TARGET mu_ecu)
  mu_add_gtest(hal_mu_ecu_host_test
    SOURCES test_mu_ecu_host.cpp
    LIBS mu_ecu_host)

  # A short scenario with the simulator's bus faults (bad CRCs, stale counters, SNA values).
  set(scenario_dir ${CMAKE_CURRENT_BINARY_DIR}/scenario)
  set(scenario_log ${scenario_dir}/iso7975_braking_in_turn_consistent.log)
  add_test(NAME hal.mu_ecu_scenario_log
    COMMAND mu_sim ${PROJECT_SOURCE_DIR}/host_sim/scenario/library/iso7975_braking_in_turn.json
            --road-mode consistent --out-dir ${scenario_dir})
  set_tests_properties(hal.mu_ecu_scenario_log PROPERTIES FIXTURES_SETUP hal_scenario_log TIMEOUT 120)

  add_executable(hal_mu_ecu_replay_test test_mu_ecu_replay.cpp)
  target_link_libraries(hal_mu_ecu_replay_test PRIVATE mu_ecu_host GTest::gtest GTest::gtest_main mu_warnings)
  add_test(NAME hal.mu_ecu_replay_pipeline COMMAND hal_mu_ecu_replay_test)
  set_tests_properties(hal.mu_ecu_replay_pipeline PROPERTIES
    ENVIRONMENT MU_SCENARIO_LOG=${scenario_log} FIXTURES_REQUIRED hal_scenario_log TIMEOUT 300)

  add_test(NAME hal.mu_ecu_replay_identical_output
    COMMAND ${CMAKE_COMMAND} -DMU_ECU=$<TARGET_FILE:mu_ecu> -DLOG=${scenario_log}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/replay_twice -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_twice.cmake)
  set_tests_properties(hal.mu_ecu_replay_identical_output PROPERTIES FIXTURES_REQUIRED hal_scenario_log TIMEOUT 300)

  # mu_ecu --trace on the scenario, lined up with the plant's truth by the diagnosis script.
  add_test(NAME hal.mu_ecu_trace_vs_truth
    COMMAND sh -c "$<TARGET_FILE:mu_ecu> --quiet --replay ${scenario_log} --out ${scenario_dir}/traced.log \
                   --trace ${scenario_dir}/trace.csv && \
                   python3 ${PROJECT_SOURCE_DIR}/host_sim/eval_tools/trace_vs_truth.py ${scenario_dir}/trace.csv \
                   ${scenario_dir}/iso7975_braking_in_turn_consistent_truth.csv --step 2")
  set_tests_properties(hal.mu_ecu_trace_vs_truth PROPERTIES FIXTURES_REQUIRED hal_scenario_log TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\n +6\\.[0-9]+ (Valid|Converging|NotExcited) ")

  # hal_mu_ecu_cli(<name> EXIT <n> ARGS <args...> [...]): mu_cli_test of mu_ecu, named hal.mu_ecu_<name>.
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  file(MAKE_DIRECTORY ${out})
  function(hal_mu_ecu_cli name)
    mu_cli_test(hal.mu_ecu_${name} PROGRAM $<TARGET_FILE:mu_ecu> ${ARGN})
  endfunction()

  hal_mu_ecu_cli(help EXIT 0 ARGS --help STDOUT "^usage: mu_ecu --can IFACE")
  hal_mu_ecu_cli(no_arguments EXIT 2 ARGS "" STDERR "mu_ecu: give either --can IFACE or --replay IN.log\nusage:")
  hal_mu_ecu_cli(unknown_option EXIT 2 ARGS --replay ${data}/malformed.log --out ${out}/x.log --fast
    STDERR "mu_ecu: unknown option --fast\n")
  hal_mu_ecu_cli(replay_without_out EXIT 2 ARGS --replay ${data}/malformed.log STDERR "--replay needs --out OUT.log")
  hal_mu_ecu_cli(bad_duration EXIT 2 ARGS --can vcan0 --duration soon STDERR "--duration: \"soon\" is not a positive")
  hal_mu_ecu_cli(missing_log EXIT 1 ARGS --replay ${data}/no_such.log --out ${out}/missing.log
    STDERR "mu_ecu: cannot read replay log '[^']*no_such.log': No such file or directory\n")
  hal_mu_ecu_cli(log_is_a_directory EXIT 1 ARGS --replay ${data} --out ${out}/dir.log
    STDERR "mu_ecu: error reading replay log '[^']*data': Is a directory\n")
  hal_mu_ecu_cli(log_without_frames EXIT 1 ARGS --replay ${data}/no_frames.log --out ${out}/none.log
    STDERR "holds no CAN frames")
  hal_mu_ecu_cli(unwritable_output EXIT 1 ARGS --replay ${data}/malformed.log --out /nonexistent_dir/out.log
    STDERR "mu_ecu: cannot write output log '/nonexistent_dir/out.log': No such file or directory\n")
  hal_mu_ecu_cli(output_device_full EXIT 1 ARGS --quiet --replay ${data}/malformed.log --out /dev/full
    STDERR "mu_ecu: cannot write output log '/dev/full': No space left on device\n")
  hal_mu_ecu_cli(unwritable_trace EXIT 1 ARGS --replay ${data}/malformed.log --out ${out}/t.log
    --trace /nonexistent_dir/t.csv
    STDERR "mu_ecu: cannot write trace '/nonexistent_dir/t.csv': No such file or directory\n")
  hal_mu_ecu_cli(trace_device_full EXIT 1 ARGS --quiet --replay ${data}/malformed.log --out ${out}/t.log --trace /dev/full
    STDERR "mu_ecu: cannot write trace '/dev/full': No space left on device\n")
  hal_mu_ecu_cli(missing_calibration EXIT 1 ARGS --calib ${data}/no_such.json --replay ${data}/malformed.log --out ${out}/c.log
    STDERR "mu_ecu: calibration refused: [^\n]*no_such.json")
  hal_mu_ecu_cli(calibration_syntax_error EXIT 1 ARGS --calib ${data}/broken_syntax.json --replay ${data}/malformed.log
    --out ${out}/c.log STDERR "mu_ecu: calibration refused: [^\n]*broken_syntax.json")
  hal_mu_ecu_cli(calibration_out_of_range EXIT 1 ARGS --calib ${data}/negative_mass.json --replay ${data}/malformed.log
    --out ${out}/c.log STDERR "mu_ecu: calibration refused: [^\n]*vehicle.mass")
  hal_mu_ecu_cli(calibration_file EXIT 0 ARGS --calib ${PROJECT_SOURCE_DIR}/firmware/calibration/c_class_default.json
    --replay ${data}/malformed.log --out ${out}/calibrated.log STDERR "replay done")
  foreach(car rwd_saloon suv)
    hal_mu_ecu_cli(calibration_file_${car} EXIT 0 ARGS --calib ${PROJECT_SOURCE_DIR}/firmware/calibration/${car}.json
      --replay ${data}/malformed.log --out ${out}/calibrated_${car}.log STDERR "replay done")
  endforeach()
  hal_mu_ecu_cli(malformed_lines_reported EXIT 0 ARGS --replay ${data}/malformed.log --out ${out}/malformed.log
    STDERR "malformed.log:2: malformed line skipped \\([^)]+\\)\n[^\n]*malformed.log:4: malformed line skipped[^\n]*\n[^\n]*malformed.log:5: malformed line skipped[^\n]*\n.*3 malformed lines skipped")
  hal_mu_ecu_cli(status_per_log_second EXIT 0 ARGS --replay ${data}/malformed.log --out ${out}/status.log
    STDERR "mu_ecu t 1.000 s \\| [A-Za-z]+ mu " REJECT "t 2.000 s")
  # A tick one whole period late is the next tick.
  hal_mu_ecu_cli(tick_jitter_too_large EXIT 2 ARGS --replay ${data}/malformed.log --out ${out}/j.log --tick-jitter 1000
    STDERR "--tick-jitter: \"1000\" is not a number of microseconds from 0 to 999 \\(under one tick")
  hal_mu_ecu_cli(seed_without_tick_jitter EXIT 2 ARGS --replay ${data}/malformed.log --out ${out}/j.log --seed 3
    STDERR "--seed picks the --tick-jitter and --tick-loss sequences")
  hal_mu_ecu_cli(tick_loss_replay EXIT 0 ARGS --quiet --replay ${data}/malformed.log --out ${out}/lossy.log
    --tick-loss 5 --tick-jitter 900 --seed 7 STDERR "replay done")
  hal_mu_ecu_cli(tick_jitter_is_for_replay EXIT 2 ARGS --can vcan0 --tick-jitter 100 STDERR "--tick-jitter is for --replay only")
  hal_mu_ecu_cli(tick_jitter_replay EXIT 0 ARGS --quiet --replay ${data}/malformed.log --out ${out}/jittered.log
    --tick-jitter 400 --seed 7 STDERR "replay done")
  hal_mu_ecu_cli(quiet EXIT 0 ARGS --quiet --replay ${data}/malformed.log --out ${out}/quiet.log
    STDERR "replay done" REJECT "mu_ecu t ")

  # Logs the tests write themselves (run_and_check.cmake), each test its own files as ctest runs them in
  # parallel: a frame line at 0 s, and one at 1.7e9 s.
  set(line0 "(0.000000) can0 0B0#0011223344556677\\n")
  set(epoch_line "(1700000000.000000) can0 0B0#0011223344556677\\n")
  # Ticking through the 1.7e9 s gap would take hours and write gigabytes: the clock jumps it instead.
  hal_mu_ecu_cli(epoch_gap_is_a_discontinuity EXIT 0 TIMEOUT 30
    WRITE_FILES ${out}/epoch_gap.log WRITE_TEXTS "${line0}${epoch_line}"
    ARGS --quiet --replay ${out}/epoch_gap.log --out ${out}/epoch_gap_out.log
    STDERR "epoch_gap.log:2: timestamp jumps ahead from 0.000000 s to 1700000000.000000 s, more than --max-gap 5.000000 s: a discontinuity. the clock jumps to it and the ECU's timing restarts there\n.* 1 timestamp discontinuities")
  hal_mu_ecu_cli(strict_stops_at_a_discontinuity EXIT 1 TIMEOUT 30
    WRITE_FILES ${out}/strict_gap.log WRITE_TEXTS "${line0}${epoch_line}" ABSENT ${out}/strict_gap_out.log
    ARGS --quiet --strict --replay ${out}/strict_gap.log --out ${out}/strict_gap_out.log
    STDERR "discontinuity. replay stopped \\(--strict\\)\nmu_ecu: --strict: replay of '[^']*strict_gap.log' stopped at a timestamp discontinuity\n$")
  hal_mu_ecu_cli(max_gap_is_configurable EXIT 0 TIMEOUT 30
    WRITE_FILES ${out}/short_gap.log WRITE_TEXTS "${line0}(3.000000) can0 0B0#0011223344556677\\n"
    ARGS --quiet --max-gap 2.5 --replay ${out}/short_gap.log --out ${out}/short_gap_out.log
    STDERR "short_gap.log:2: timestamp jumps ahead [^\n]*, more than --max-gap 2.500000 s")
  hal_mu_ecu_cli(backwards_discontinuity EXIT 0 TIMEOUT 30
    WRITE_FILES ${out}/back_gap.log WRITE_TEXTS "${epoch_line}${line0}"
    ARGS --quiet --replay ${out}/back_gap.log --out ${out}/back_gap_out.log
    STDERR "back_gap.log:2: timestamp jumps back from 1700000000.000000 s to 0.000000 s, [^\n]*the rest of the log goes on from the latest time\n")
  # A timestamp near INT64_MAX used to overflow the virtual clock: the frame is skipped with the reason.
  hal_mu_ecu_cli(timestamp_beyond_the_clock EXIT 0 TIMEOUT 30
    WRITE_FILES ${out}/huge_time.log WRITE_TEXTS "${line0}(9223372036854.775807) can0 0B0#0011223344556677\\n"
    ARGS --quiet --replay ${out}/huge_time.log --out ${out}/huge_time_out.log
    STDERR "huge_time.log:2: timestamp 9223372036854.775807 s is beyond the replay clock's range \\(up to [0-9.]+ s\\): frame skipped\n")
  hal_mu_ecu_cli(bad_max_gap EXIT 2 ARGS --replay ${data}/malformed.log --out ${out}/x.log --max-gap 0
    STDERR "--max-gap: \"0\" is not a positive number of seconds")
  hal_mu_ecu_cli(strict_is_for_replay EXIT 2 ARGS --can vcan0 --strict STDERR "--strict is for --replay only")

  # Outputs never overwrite an input or each other, by any name; a failed run leaves no file behind.
  foreach(way same symlink hard_link)
    set(input ${out}/own_${way}.log)
    set(output ${input})
    set(link_args)
    if(NOT way STREQUAL "same")
      string(TOUPPER ${way} kind)
      set(output ${out}/own_${way}_link.log)
      set(link_args ${kind} ${output})
    endif()
    hal_mu_ecu_cli(out_is_the_input_${way} EXIT 2 WRITE_FILES ${input} WRITE_TEXTS "${line0}" UNCHANGED ${link_args}
      ARGS --replay ${input} --out ${output}
      STDERR "mu_ecu: --out '[^']*' is the same file as --replay '[^']*own_${way}.log': refusing to overwrite it\n")
  endforeach()
  hal_mu_ecu_cli(trace_is_the_input EXIT 2 WRITE_FILES ${out}/traced_in.log WRITE_TEXTS "${line0}" UNCHANGED
    ARGS --replay ${out}/traced_in.log --out ${out}/traced_in_out.log --trace ${out}/traced_in.log
    STDERR "mu_ecu: --trace '[^']*traced_in.log' is the same file as --replay '[^']*traced_in.log'")
  hal_mu_ecu_cli(trace_is_the_out EXIT 2 WRITE_FILES ${out}/both_in.log WRITE_TEXTS "${line0}" ABSENT ${out}/both.log
    ARGS --replay ${out}/both_in.log --out ${out}/both.log --trace ${out}/./both.log
    STDERR "mu_ecu: --trace '[^']*both.log' is the same file as --out '[^']*both.log'")
  hal_mu_ecu_cli(out_is_the_calibration EXIT 2 WRITE_FILES ${out}/calib_in.log ${out}/calib_in.json
    WRITE_TEXTS "${line0}" "{}" UNCHANGED
    ARGS --replay ${out}/calib_in.log --calib ${out}/calib_in.json --out ${out}/calib_in.json
    STDERR "mu_ecu: --out '[^']*calib_in.json' is the same file as --calib")
  # The output of a failed run does not replace the file that was there, nor is it left half-written.
  hal_mu_ecu_cli(failed_run_keeps_the_old_output EXIT 1 TIMEOUT 30 WRITE_FILES ${out}/kept_in.log ${out}/kept.log
    WRITE_TEXTS "${line0}${epoch_line}" "an older output\\n" UNCHANGED
    ARGS --quiet --strict --replay ${out}/kept_in.log --out ${out}/kept.log STDERR "stopped at a timestamp discontinuity")
  hal_mu_ecu_cli(replay_from_standard_input EXIT 0 WRITE_FILES ${out}/from_stdin.log WRITE_TEXTS "${line0}"
    STDIN ${out}/from_stdin.log ARGS --quiet --replay - --out ${out}/from_stdin_out.log
    STDERR "replay done: [^\n]* 1 frames in")
  hal_mu_ecu_cli(out_to_standard_output EXIT 0 WRITE_FILES ${out}/to_stdout.log WRITE_TEXTS "${line0}"
    ARGS --quiet --replay ${out}/to_stdout.log --out - STDOUT "^\\(0000000000.001000\\) can0 300#" STDERR "replay done")

  # No AF_CAN in this kernel, or no such interface in one that has it: both refuse with the reason.
  hal_mu_ecu_cli(missing_interface EXIT 1 ARGS --can mu_nosuch0 --duration 1
    STDERR "mu_ecu: cannot open CAN interface 'mu_nosuch0': (this kernel has no SocketCAN support|no such network interface)")
endif()
