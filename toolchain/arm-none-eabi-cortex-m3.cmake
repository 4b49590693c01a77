# Cross-compiles the ztrack core as bare-metal Cortex-M3 firmware (no FPU: -mfloat-abi=soft)
# with Debian's gcc-arm-none-eabi and newlib-nano, for QEMU's mps2-an385 board. This build is
# the fixed-point proof of issue 14: the images of platform/cortex-m/m3 run the integer-only
# Q31.32 Scalar and their build fails if the fixed-point code needs a floating-point helper.
# platform/cortex-m/m3/run-qemu-an385.sh is the CMAKE_CROSSCOMPILING_EMULATOR (semihosting).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m3)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the firmware")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the firmware")
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Which firmware directory the top-level CMakeLists.txt adds for this Generic build.
set(ZTRACK_FW_BOARD "mps2-an385" CACHE STRING "Cortex-M board of the firmware build")

set(ZTRACK_MCU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${ZTRACK_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${ZTRACK_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${ZTRACK_MCU_FLAGS}")
# -O2 as for the Cortex-M4F (toolchain/arm-none-eabi-cortex-m4f.cmake, docs/cross-compilation.md).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C flags, Release (firmware: -O2)")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "C++ flags, Release (firmware: -O2)")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ZTRACK_MCU_FLAGS} --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3Config.cmake (headers only, any architecture)")

set(CMAKE_CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_LIST_DIR}/../platform/cortex-m/m3/run-qemu-an385.sh")
