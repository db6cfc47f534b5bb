# Cortex-M4F: single-precision FPU only (fpv4-sp-d16), hard-float ABI. QEMU machine mps2-an386.
set(MU_CPU cortex-m4f)
set(MU_QEMU_MACHINE mps2-an386)
set(MU_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
