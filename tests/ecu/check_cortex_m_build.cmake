# cmake -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm -DSRC=freestanding_check.cpp
#       -DINC="dir1;dir2" -DOUT=obj -P check_cortex_m_build.cmake
# Compiles the protocol/ECU headers for a Cortex-M4F (hard float, no exceptions, no RTTI,
# project warnings as errors) and fails if the float instantiation of the ECU step pulls
# in software double-precision helpers (__aeabi_d*) or any heap/OS symbol.
set(flags -std=c++17 -O2 -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
    -fno-exceptions -fno-rtti -ffunction-sections -Wall -Wextra -Wpedantic -Werror -Wshadow
    -Wconversion -Wno-sign-conversion -Wdouble-promotion -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE)
set(incs)
foreach(d IN LISTS INC)
  list(APPEND incs -I${d})
endforeach()
execute_process(COMMAND ${CXX} ${flags} ${incs} -c ${SRC} -o ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "Cortex-M4F compile failed:\n${out}${err}")
endif()
# Undefined symbols referenced from the float step's own section.
execute_process(COMMAND ${NM} -u ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE syms)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed")
endif()
message(STATUS "undefined symbols:\n${syms}")
foreach(bad malloc free _Znwj _Znaj __cxa_throw __cxa_allocate_exception printf puts)
  string(REGEX MATCH "[ \t]${bad}\n" hit "${syms}")
  if(hit)
    message(FATAL_ERROR "Cortex-M4F object references ${bad}")
  endif()
endforeach()
# The double instantiation needs soft-double by design; check the float one alone.
execute_process(COMMAND ${CXX} ${flags} ${incs} -DZT_FLOAT_ONLY -c ${SRC} -o ${OUT}.f.o
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "Cortex-M4F float-only compile failed:\n${out}${err}")
endif()
execute_process(COMMAND ${NM} -u ${OUT}.f.o OUTPUT_VARIABLE fsyms)
string(REGEX MATCHALL "__aeabi_d[a-z0-9]+|__aeabi_[fil]2d|__aeabi_d2[a-z]+" dbl "${fsyms}")
if(dbl)
  message(FATAL_ERROR "float ECU step uses software double: ${dbl}")
endif()
message(STATUS "Cortex-M4F build ok; float step free of software double")
