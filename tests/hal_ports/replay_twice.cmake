# Replays one log twice through mu_ecu and requires byte-identical output logs.
#   cmake -DMU_ECU=<exe> -DLOG=<in.log> -DWORK=<dir> -P replay_twice.cmake

file(MAKE_DIRECTORY ${WORK})
foreach(run first second)
  execute_process(COMMAND ${MU_ECU} --replay ${LOG} --out ${WORK}/${run}.log --quiet
    RESULT_VARIABLE status ERROR_VARIABLE stderr TIMEOUT 300)
  if(NOT status STREQUAL "0")
    message(FATAL_ERROR "${run} replay: exit status ${status}\n${stderr}")
  endif()
endforeach()
file(SIZE ${WORK}/first.log size)
if(size EQUAL 0)
  message(FATAL_ERROR "the replay wrote no output frames")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/first.log ${WORK}/second.log RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "two replays of ${LOG} differ")
endif()
message(STATUS "${size} bytes, identical")
