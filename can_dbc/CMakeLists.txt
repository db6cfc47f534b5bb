# The CAN contract: the DBC, the project's DBC parser and C++ code generator, the bit-level
# pack/unpack primitive the generated code uses, and the E2E Profile 1 library.

set(MU_DBCGEN ${CMAKE_CURRENT_SOURCE_DIR}/dbcgen/dbcgen.py CACHE INTERNAL "DBC code generator")
file(GLOB MU_DBCGEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dbcgen/*.py)
set(MU_DBCGEN_SOURCES ${MU_DBCGEN_SOURCES} CACHE INTERNAL "DBC code generator sources")

# Header-only primitives used by generated codecs and by the E2E library.
add_library(mu_can_bits INTERFACE)
target_include_directories(mu_can_bits INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(mu_e2e INTERFACE)
target_link_libraries(mu_e2e INTERFACE mu_can_bits)

# mu_dbc_codec(<target> DBC <file.dbc> NAMESPACE <c++::ns> HEADER <name.hpp>)
# Generates a header-only codec from a DBC at build time; link <target> and #include "<name.hpp>".
function(mu_dbc_codec target)
  cmake_parse_arguments(ARG "" "DBC;NAMESPACE;HEADER" "" ${ARGN})
  foreach(required DBC NAMESPACE HEADER)
    if(NOT ARG_${required})
      message(FATAL_ERROR "mu_dbc_codec(${target}): ${required} is required")
    endif()
  endforeach()
  get_filename_component(dbc ${ARG_DBC} ABSOLUTE)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/${target})
  set(out ${out_dir}/${ARG_HEADER})
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND Python3::Interpreter ${MU_DBCGEN} --namespace ${ARG_NAMESPACE} --output ${out} ${dbc}
    DEPENDS ${dbc} ${MU_DBCGEN_SOURCES}
    COMMENT "dbcgen: ${ARG_HEADER} from ${ARG_DBC}"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS ${out})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_generate)
  target_include_directories(${target} INTERFACE ${out_dir})
  target_link_libraries(${target} INTERFACE mu_can_bits)
endfunction()

# The ECU's own contract (docs/can_interface.md).
mu_dbc_codec(mu_ecu_codec DBC ${CMAKE_CURRENT_SOURCE_DIR}/mu_ecu.dbc NAMESPACE mu::can HEADER mu_ecu_dbc.hpp)

# Host tool: decode a candump log against the contract.
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(mu_decode tools/mu_decode.cpp)
  target_link_libraries(mu_decode PRIVATE mu_ecu_codec mu_e2e mu_canlog mu_canlog_stdio mu_warnings)
  install(TARGETS mu_decode RUNTIME DESTINATION bin)
endif()
