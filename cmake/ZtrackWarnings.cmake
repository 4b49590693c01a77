# Warnings for project code: on everywhere, errors for our own targets.
# Use ztrack_warnings(<target>) on every target the project defines; ZTRACK_WARNING_FLAGS
# is the list itself (also given to the Cortex-M4F compile check, ZtrackCoreChecks.cmake).
set(ZTRACK_WARNING_FLAGS -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wcast-align)
function(ztrack_warnings target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE ${ZTRACK_WARNING_FLAGS})
endfunction()
