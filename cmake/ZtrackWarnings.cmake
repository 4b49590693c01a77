# Warnings for project code: on everywhere, errors for our own targets.
# Use ztrack_warnings(<target>) on every target the project defines.
function(ztrack_warnings target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wcast-align)
endfunction()
