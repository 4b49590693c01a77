# cmake -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm -DSRC=fixed_vectors.cpp -DOUT=x.o "-DINC=a;b"
#       "-DSYS_INC=c" "-DWARNINGS=..." -DCHECK=check_no_float.cmake -P fixed_m3_check.cmake
# Host-preset guard of issue 14: compiles the fixed-point translation unit of the Cortex-M3 image
# for a Cortex-M3 without FPU (soft-float ABI, -O2, project warnings as errors) and applies the
# image's nm check (platform/cortex-m/m3/check_no_float.cmake) to the object, so the host test
# suite also fails when the fixed-point code starts to need floating point.
set(flags -std=c++17 -O2 -mcpu=cortex-m3 -mthumb -mfloat-abi=soft -fno-exceptions -fno-rtti
    -ffunction-sections ${WARNINGS} -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE)
set(incs)
foreach(d IN LISTS INC)
  list(APPEND incs "-I${d}")
endforeach()
foreach(d IN LISTS SYS_INC)
  list(APPEND incs "-isystem" "${d}")
endforeach()
execute_process(COMMAND ${CXX} ${flags} ${incs} -c ${SRC} -o ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "Cortex-M3 compile failed:\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DNM=${NM} -DOBJECTS=${OUT} -P ${CHECK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the fixed-point code needs floating point on a Cortex-M3")
endif()
