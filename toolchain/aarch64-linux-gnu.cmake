# Cross-compiles ztrack for the aarch64 Linux ECU with Debian's
# g++-aarch64-linux-gnu. Tests run on the build machine through qemu-user
# (package qemu-user): ctest prefixes every test command with
# CMAKE_CROSSCOMPILING_EMULATOR, and cmake/CppUTestDiscover.cmake lists the
# tests of each CppUTest binary through it too.
#
# Libraries come from Debian multiarch: CppUTest for arm64 is
# libcpputest-dev:arm64 (headers in /usr/include, archives in
# /usr/lib/aarch64-linux-gnu); scripts/test adds the arm64 architecture and
# installs it when missing. Eigen and nlohmann-json are architecture-independent
# headers under /usr/include and /usr/share: the root "/" is searched for them,
# "/usr/aarch64-linux-gnu" for the cross C library.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(ZTRACK_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${ZTRACK_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${ZTRACK_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${ZTRACK_CROSS_TRIPLE})

set(CMAKE_FIND_ROOT_PATH "/usr/${ZTRACK_CROSS_TRIPLE}" "/")
# Programs (python3, qemu, ...) are the build machine's; libraries, headers and
# CMake packages only from the roots above, so no x86-64 archive can be picked.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# -L: the dynamic loader and shared libraries of the target live under this prefix.
set(CMAKE_CROSSCOMPILING_EMULATOR "qemu-aarch64;-L;/usr/${ZTRACK_CROSS_TRIPLE}")

# qemu-user runs the tests 10-20x slower than native: ztrack_add_cpputest multiplies
# each test's TIMEOUT by this factor.
set(ZTRACK_EMULATOR_TIMEOUT_SCALE 10)
