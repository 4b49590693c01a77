# cmake -DCHECK=<ZtrackCheckIncludeRules.cmake> -DROOT=<planted tree> -P expect_violations.cmake
# The include-rule check must fail on the planted tree and name each planted violation.
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${ROOT} -P ${CHECK} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "the include-rule check passed on the planted violations:\n${out}${err}")
endif()
foreach(expect "platform/ includes vehicle_can_node.hpp, a header of sim/"
               "platform/ includes the sim/ header ztrack/sim/scenario.hpp"
               "platform/ links ztrack_sim" "platform/ builds or includes from sim/"
               "core/ includes <unistd.h>" "core/ includes the hal/ header ztrack/hal/can_bus.hpp"
               "6 violations")
  string(FIND "${out}${err}" "${expect}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "the check did not report '${expect}':\n${out}${err}")
  endif()
endforeach()
message(STATUS "the check fails on the planted tree, naming all 6 violations")
