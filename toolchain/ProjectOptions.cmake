# Project-wide compile options, shared by host and cross builds.

# Warnings are errors for project code only; third-party headers come in as SYSTEM includes.
add_library(mu_warnings INTERFACE)
target_compile_options(mu_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion
  -Wcast-align -Wnull-dereference -Wold-style-cast -Wnon-virtual-dtor -Wundef
  $<$<COMPILE_LANGUAGE:CXX>:-Woverloaded-virtual>
  -Werror)

# Nothing in the project reads errno, and with it the compiler must keep a library call behind every
# sqrt (the tyre formulas take several per wheel and step); IEEE results are unchanged.
add_compile_options(-fno-math-errno)
# The same rounding on every build: GCC fuses a*b+c into one FMA where the CPU has one (the Cortex-M4F
# and M7 do, the x86-64 baseline does not), so host and target would round differently at every
# multiply-add and decide differently wherever a value sits at a threshold (gate, excitation, status).
add_compile_options(-ffp-contract=off)

# "host" preset: optimised with asserts on (Release without NDEBUG).
set(CMAKE_C_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)

option(MU_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MU_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Instrumented code runs ~200x slower: long-run tests shorten themselves under this definition.
  add_compile_definitions(MU_SANITIZED_BUILD)
endif()

# Eigen: fixed-size types only; the same alignment choice in every translation unit (docs/background.md 5.1).
macro(mu_find_eigen)
  add_library(mu_eigen INTERFACE)
  if(CMAKE_CROSSCOMPILING)
    # The cross toolchain hides host packages; Eigen is header-only, so use the host headers directly.
    find_path(MU_EIGEN_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
    target_include_directories(mu_eigen SYSTEM INTERFACE ${MU_EIGEN_INCLUDE_DIR})
  else()
    find_package(Eigen3 3.4 REQUIRED NO_MODULE)
    target_link_libraries(mu_eigen INTERFACE Eigen3::Eigen)
  endif()
  target_compile_definitions(mu_eigen INTERFACE EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE EIGEN_MAX_ALIGN_BYTES=0)
endmacro()
