# Shared part of the bare-metal arm-none-eabi toolchain files. The including file sets MU_MCU_FLAGS and MU_CPU.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no linker script during compiler checks
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "")

# -fstack-usage/-fcallgraph-info=su: per-function stack frames (*.su; *.ci keyed by mangled name) for
# toolchain/analysis/stack_usage.py.
set(MU_COMMON_FLAGS "${MU_MCU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${MU_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${MU_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fno-unwind-tables -fno-asynchronous-unwind-tables")
set(CMAKE_ASM_FLAGS_INIT "${MU_MCU_FLAGS} -x assembler-with-cpp")
# nano.specs without nosys.specs: nothing provides _sbrk, so any path to malloc fails to link.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${MU_MCU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--print-memory-usage")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_EXECUTABLE_SUFFIX_C .elf)
set(CMAKE_EXECUTABLE_SUFFIX_CXX .elf)
