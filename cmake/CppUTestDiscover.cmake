# Runs at ctest time (TEST_INCLUDE_FILES): lists the tests of one CppUTest
# executable with "-ln" and registers each as its own CTest test, run with
# "-sg GROUP -sn NAME". Inputs: ZT_EXE, ZT_EMULATOR, ZT_LABELS, ZT_TIMEOUT, ZT_PREFIX.
if(NOT EXISTS "${ZT_EXE}")
  add_test("${ZT_PREFIX}.NOT_BUILT" "${ZT_EXE}")
  return()
endif()
execute_process(COMMAND ${ZT_EMULATOR} "${ZT_EXE}" -ln
  OUTPUT_VARIABLE zt_out RESULT_VARIABLE zt_rc ERROR_VARIABLE zt_err
  WORKING_DIRECTORY "${ZT_WORKDIR}")
if(NOT zt_rc EQUAL 0)
  # Make the failure visible as a failing test rather than silently no tests.
  add_test("${ZT_PREFIX}.LIST_FAILED" ${ZT_EMULATOR} "${ZT_EXE}" -ln)
  set_tests_properties("${ZT_PREFIX}.LIST_FAILED" PROPERTIES WILL_FAIL FALSE)
  return()
endif()
string(STRIP "${zt_out}" zt_out)
string(REGEX REPLACE "[ \t\r\n]+" ";" zt_list "${zt_out}")
foreach(zt_t IN LISTS zt_list)
  if(zt_t MATCHES "^([^.]+)\\.(.+)$")
    set(zt_group "${CMAKE_MATCH_1}")
    set(zt_name "${CMAKE_MATCH_2}")
    add_test("${ZT_PREFIX}.${zt_t}" ${ZT_EMULATOR} "${ZT_EXE}" -sg "${zt_group}" -sn "${zt_name}")
    set_tests_properties("${ZT_PREFIX}.${zt_t}" PROPERTIES
      LABELS "${ZT_LABELS}" TIMEOUT "${ZT_TIMEOUT}" WORKING_DIRECTORY "${ZT_WORKDIR}"
      FAIL_REGULAR_EXPRESSION "Errors \\(|[1-9][0-9]* failures|, 0 ran,")
  endif()
endforeach()
