# CppUTest from Debian's cpputest package (or a cross sysroot), found directly:
# Debian's CppUTest 4.0 CMake package config derives its prefix as /usr/lib and
# looks for /usr/lib/include, so it is not used. The result is the imported
# target CppUTest::CppUTest (with CppUTestExt) and the function
# ztrack_add_cpputest(), which builds a test executable and registers every test
# in it with CTest (discovered at ctest time with "-ln", through
# CMAKE_CROSSCOMPILING_EMULATOR when cross-compiling).
include_guard(GLOBAL)

find_path(CPPUTEST_INCLUDE_DIR CppUTest/TestHarness.h)
find_library(CPPUTEST_LIBRARY NAMES libCppUTest.a CppUTest)
find_library(CPPUTEST_EXT_LIBRARY NAMES libCppUTestExt.a CppUTestExt)
if(NOT CPPUTEST_INCLUDE_DIR OR NOT CPPUTEST_LIBRARY OR NOT CPPUTEST_EXT_LIBRARY)
  message(FATAL_ERROR "CppUTest not found (install Debian's cpputest; scripts/test does): "
    "include=${CPPUTEST_INCLUDE_DIR} lib=${CPPUTEST_LIBRARY} ext=${CPPUTEST_EXT_LIBRARY}")
endif()
if(NOT TARGET CppUTest::CppUTest)
  add_library(CppUTest::CppUTest INTERFACE IMPORTED)
  set_target_properties(CppUTest::CppUTest PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CPPUTEST_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CPPUTEST_EXT_LIBRARY};${CPPUTEST_LIBRARY}")
endif()
message(STATUS "CppUTest: ${CPPUTEST_INCLUDE_DIR}, ${CPPUTEST_LIBRARY}")

set(ZTRACK_CPPUTEST_DISCOVER_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/CppUTestDiscover.cmake")

# ztrack_add_cpputest(NAME SOURCES s... [LIBS l...] [LABELS l...] [TIMEOUT sec])
function(ztrack_add_cpputest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(CMAKE_CROSSCOMPILING_EMULATOR AND ZTRACK_EMULATOR_TIMEOUT_SCALE)
    # Emulated (qemu-user) runs are 10-20x slower: scale the budget (toolchain/aarch64-linux-gnu.cmake).
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${ZTRACK_EMULATOR_TIMEOUT_SCALE}")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} ztrack_test_main CppUTest::CppUTest)
  ztrack_warnings(${name})
  set(labels unit ${ARG_LABELS})
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_include.cmake")
  set(emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  file(GENERATE OUTPUT "${include_file}" CONTENT
"set(ZT_EXE \"$<TARGET_FILE:${name}>\")
set(ZT_EMULATOR \"${emulator}\")
set(ZT_LABELS \"${labels}\")
set(ZT_TIMEOUT \"${ARG_TIMEOUT}\")
set(ZT_PREFIX \"${name}\")
set(ZT_WORKDIR \"${CMAKE_CURRENT_BINARY_DIR}\")
include(\"${ZTRACK_CPPUTEST_DISCOVER_SCRIPT}\")
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()
