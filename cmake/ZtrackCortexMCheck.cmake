# cmake -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm -DSRC=x.cpp -DOUT=x.o "-DINC=a;b"
#       "-DSYS_INC=c;d" "-DWARNINGS=-Wall;..." [-DFORBID_DOUBLE=ON] [-DFLOAT_ONLY_DEFINE=NAME] -P ZtrackCortexMCheck.cmake
# (run by the tests that ztrack_add_cortex_m_compile_check() registers)
# Compiles SRC for a Cortex-M4F (hard float, -fno-exceptions -fno-rtti, project warnings as
# errors; INC with -I so that the warnings apply to those headers, SYS_INC with -isystem) and
# fails if the object needs the heap, exceptions, RTTI or stdio. FORBID_DOUBLE: the object
# must not need software double arithmetic or double libm either. FLOAT_ONLY_DEFINE: compile
# SRC a second time with -D<that> (the float instantiations alone) and apply the double
# rule to that object.
# WARNINGS: the project's ZTRACK_WARNING_FLAGS (cmake/ZtrackWarnings.cmake).
if(NOT WARNINGS)
  message(FATAL_ERROR "ZtrackCortexMCheck.cmake: -DWARNINGS=<the project's warning flags> missing")
endif()
set(flags -std=c++17 -O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
    -fno-exceptions -fno-rtti -ffunction-sections ${WARNINGS}
    -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE)
set(incs)
foreach(d IN LISTS INC)
  list(APPEND incs "-I${d}")
endforeach()
foreach(d IN LISTS SYS_INC)
  list(APPEND incs "-isystem" "${d}")
endforeach()
set(heap_rule "malloc|calloc|realloc|free|_Znwj.*|_Znaj.*|_ZdlPv.*|_ZdaPv.*|__cxa_throw|__cxa_allocate_exception|__gxx_personality_v0|printf|puts")
# _Znwj.*/_Znaj.*: also the nothrow and aligned operator new; __aeabi_(u)i2d/(u)l2d: integer
# to double conversions; the libm names are the double ones (the float ones end in f).
set(double_rule "__aeabi_d[a-z0-9]+|__aeabi_(f|i|ui|l|ul)2d|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|sqrt|cbrt|hypot|fmod|exp|exp2|expm1|log|log2|log10|log1p|pow|floor|ceil|round|lround|trunc|fabs|fmin|fmax|copysign|ldexp|frexp|modf")

# Compiles with extra flags ARGN into obj and returns the undefined symbols (names) in out_var.
function(zt_compile_undefined obj out_var)
  execute_process(COMMAND ${CXX} ${flags} ${incs} ${ARGN} -c ${SRC} -o ${obj}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "Cortex-M4F compile failed (${ARGN}):\n${out}${err}")
  endif()
  execute_process(COMMAND ${NM} -u ${obj} RESULT_VARIABLE rc OUTPUT_VARIABLE undef)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -u ${obj} failed")
  endif()
  string(REGEX MATCHALL "[A-Za-z_][A-Za-z0-9_]*" syms "${undef}")
  list(REMOVE_ITEM syms U)
  set(${out_var} "${syms}" PARENT_SCOPE)
endfunction()

# Fails if one of syms matches ^(rule)$.
function(zt_forbid what rule syms)
  set(bad)
  foreach(s IN LISTS syms)
    if(s MATCHES "^(${rule})$")
      list(APPEND bad ${s})
    endif()
  endforeach()
  if(bad)
    message(FATAL_ERROR "Cortex-M4F object needs ${what}: ${bad}\nall undefined: ${syms}")
  endif()
endfunction()

zt_compile_undefined(${OUT} syms)
zt_forbid("the heap, exceptions, RTTI or stdio" "${heap_rule}" "${syms}")
if(FORBID_DOUBLE)
  zt_forbid("software double or double libm" "${double_rule}" "${syms}")
endif()
message(STATUS "Cortex-M4F build ok, undefined symbols: ${syms}")
if(FLOAT_ONLY_DEFINE)
  zt_compile_undefined(${OUT}.f.o fsyms -D${FLOAT_ONLY_DEFINE})
  zt_forbid("the heap, exceptions, RTTI or stdio (float only)" "${heap_rule}" "${fsyms}")
  zt_forbid("software double or double libm (float only)" "${double_rule}" "${fsyms}")
  message(STATUS "Cortex-M4F float-only build ok (-D${FLOAT_ONLY_DEFINE}), free of software double")
endif()
