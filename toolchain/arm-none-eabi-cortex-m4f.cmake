# Cross-compiles the ztrack core as bare-metal Cortex-M4F firmware with Debian's
# gcc-arm-none-eabi, libnewlib-arm-none-eabi and libstdc++-arm-none-eabi-newlib
# (newlib-nano). The images run in QEMU's mps2-an386 board (Cortex-M4 with the
# single-precision FPU) through platform/cortex-m/run-qemu.sh, which is the
# CMAKE_CROSSCOMPILING_EMULATOR: output and exit status come back by semihosting.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the firmware")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the firmware")
# Compiler checks link no executable (there is no start-up code yet at that point).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(ZTRACK_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${ZTRACK_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${ZTRACK_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${ZTRACK_MCU_FLAGS}")
# Release is -O2 here, not CMake's -O3: at -O3 ztrack-fw-paper no longer fits the
# 64 KiB flash budget (81 KiB against 58 KiB when measured; -O3 saves ~29 % of the
# instructions per step, -Os costs ~50 % more for 47 KiB: docs/cross-compilation.md).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C flags, Release (firmware: -O2)")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C++ flags, Release (firmware: -O2)")
# nano.specs: newlib-nano C and C++ libraries; nosys.specs: no OS system calls
# (the only I/O is semihosting, done by platform/cortex-m itself). The start-up
# code is ours (-nostartfiles); unused sections are dropped.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ZTRACK_MCU_FLAGS} --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections")

# Only the cross C library is searched; Eigen's CMake package (architecture-
# independent headers) is found at its Debian location directly.
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3Config.cmake (headers only, any architecture)")

# Runs a firmware image in qemu-system-arm -M mps2-an386 with semihosting.
set(CMAKE_CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_LIST_DIR}/../platform/cortex-m/run-qemu.sh")
