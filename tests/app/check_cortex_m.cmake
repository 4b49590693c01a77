# Compiles SRC for a Cortex-M4F (hard float, -fno-exceptions -fno-rtti, project warnings as
# errors) and fails if the object needs the heap, exceptions, RTTI or double arithmetic.
# cmake -DCXX=... -DNM=... -DSRC=... -DINC=core/include "-DSYS_INC=eigen;..." -DOUT=... -P check_cortex_m.cmake
# (INC with -I so that the project's warnings apply to its headers; SYS_INC with -isystem.)
set(incs "-I${INC}")
foreach(i IN LISTS SYS_INC)
  list(APPEND incs "-isystem" "${i}")
endforeach()
execute_process(COMMAND ${CXX} -std=c++17 -O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
    -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion
    -Wdouble-promotion -Wcast-align -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE ${incs} -c ${SRC} -o ${OUT}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compile failed:\n${err}")
endif()
execute_process(COMMAND ${NM} -u ${OUT} OUTPUT_VARIABLE undef RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed")
endif()
string(REGEX MATCHALL "[A-Za-z_][A-Za-z0-9_]*" syms "${undef}")
set(bad "")
foreach(s IN LISTS syms)
  if(s MATCHES "^(malloc|calloc|realloc|free|_Znwj|_Znaj|_ZdlPv.*|_ZdaPv.*|__cxa_throw|__cxa_allocate_exception|__gxx_personality_v0|__aeabi_d[a-z0-9]+|__aeabi_[fi]2d|__aeabi_l2d|sin|cos|tan|atan|atan2|sqrt|hypot|fmod|exp|log)$")
    list(APPEND bad ${s})
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "forbidden symbols (heap, exceptions or double math) needed: ${bad}\nall undefined: ${undef}")
endif()
string(REPLACE "\n" " " one "${undef}")
message(STATUS "ok, undefined symbols: ${one}")
