# Cortex-M7 with the double-precision FPU (fpv5-d16), hard-float ABI. QEMU machine mps2-an500.
set(MU_CPU cortex-m7)
set(MU_QEMU_MACHINE mps2-an500)
set(MU_MCU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
