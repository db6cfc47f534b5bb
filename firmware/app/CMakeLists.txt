# The ECU application: scheduler, RX monitors, conditioning, estimator task, publisher, diagnostics and
# degraded modes. Built for the host (mu_ecu, tests) and the target alike: no heap, no exceptions, no OS.

set(app_sources conditioning.cpp degraded_modes.cpp ecu.cpp publisher.cpp rx_content.cpp rx_inputs.cpp rx_monitor.cpp
                scheduler.cpp)
function(mu_add_firmware_app name)
  add_library(${name} STATIC ${app_sources})
  # Headers are included as "app/<name>.hpp".
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/hal/include)
  target_link_libraries(${name} PUBLIC mu_estimator mu_ecu_codec mu_e2e PRIVATE mu_warnings)
  if(MU_TARGET_BUILD)
    # The image is built for size (MinSizeRel), but the estimator (header-only, instantiated here) is fixed-size
    # Eigen code that -Os leaves as calls per coefficient: -O2 halves the step (README "Cost on the target").
    target_compile_options(${name} PRIVATE -O2)
  endif()
endfunction()

mu_add_firmware_app(mu_firmware_app)
if(MU_TARGET_BUILD)
  # The same application with the estimator's profiling probes, for the target's mu_fw_profile image. The
  # definition is PUBLIC: every translation unit of that image must see the same estimator code.
  mu_add_firmware_app(mu_firmware_app_profiled)
  target_compile_definitions(mu_firmware_app_profiled PUBLIC MU_ESTIMATOR_PROFILE)
endif()
