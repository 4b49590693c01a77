# cmake -DROOT=<source tree> -P ZtrackCheckIncludeRules.cmake  (ctest arch.include_rules)
# The dependency rules of docs/architecture.md, on the source text:
#  1. nothing under platform/ includes a sim/ header ("ztrack/sim/...", a path through
#     sim/, or a header that exists only under sim/), and no platform/ CMake file links
#     ztrack_sim or names a sim/ source;
#  2. no core/ header includes an OS header or a hal/ header: <...> includes must be
#     non-OS C++ standard headers of the list below or Eigen, "..." includes must be
#     "ztrack/..." headers that exist in core/include (or core/instances/include, the compiled
#     instances of the core templates) and are not ztrack/hal/.
# Each violation is one line "<file>: <rule>"; any violation fails.
cmake_minimum_required(VERSION 3.25)
set(core_std_allowed cstddef cstdint climits cfloat limits type_traits utility array initializer_list
    algorithm numeric iterator tuple optional cmath cstring bitset ratio atomic)
set(n_bad 0)
macro(violation text)
  message(STATUS "include rule violated: ${text}")
  math(EXPR n_bad "${n_bad} + 1")
endmacro()

# headers that exist under sim/ (by file name) and under core/, hal/, platform/
file(GLOB_RECURSE sim_headers RELATIVE ${ROOT} ${ROOT}/sim/*.hpp ${ROOT}/sim/*.h)
set(sim_names "")
foreach(h IN LISTS sim_headers)
  get_filename_component(n "${h}" NAME)
  list(APPEND sim_names "${n}")
endforeach()
file(GLOB_RECURSE other_headers ${ROOT}/core/*.hpp ${ROOT}/hal/*.hpp ${ROOT}/platform/*.hpp ${ROOT}/platform/*.h)
set(other_names "")
foreach(h IN LISTS other_headers)
  get_filename_component(n "${h}" NAME)
  list(APPEND other_names "${n}")
endforeach()

# 1. platform/ never includes sim/
file(GLOB_RECURSE platform_sources ${ROOT}/platform/*.hpp ${ROOT}/platform/*.cpp ${ROOT}/platform/*.h
     ${ROOT}/platform/*.c)
set(n_files 0)
foreach(f IN LISTS platform_sources)
  math(EXPR n_files "${n_files} + 1")
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
      set(inc "${CMAKE_MATCH_1}")
      get_filename_component(inc_name "${inc}" NAME)
      if(inc MATCHES "^ztrack/sim/" OR inc MATCHES "(^|/)sim/")
        violation("${f}: platform/ includes the sim/ header ${inc}")
      elseif(inc_name IN_LIST sim_names AND NOT inc_name IN_LIST other_names)
        violation("${f}: platform/ includes ${inc}, a header of sim/")
      endif()
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE platform_cmake ${ROOT}/platform/CMakeLists.txt ${ROOT}/platform/*.cmake)
foreach(f IN LISTS platform_cmake)
  math(EXPR n_files "${n_files} + 1")
  file(READ "${f}" text)
  string(REGEX REPLACE "#[^\n]*" "" code "${text}")  # comments may name sim/
  if(code MATCHES "(^|[^A-Za-z0-9_])ztrack_sim([^A-Za-z0-9_]|$)")
    violation("${f}: platform/ links ztrack_sim")
  endif()
  if(code MATCHES "[}/]sim/")
    violation("${f}: platform/ builds or includes from sim/")
  endif()
endforeach()

# 2. core/ headers: no OS header, no hal/ header
file(GLOB_RECURSE core_headers ${ROOT}/core/*.hpp ${ROOT}/core/*.h)
foreach(f IN LISTS core_headers)
  math(EXPR n_files "${n_files} + 1")
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
      set(inc "${CMAKE_MATCH_1}")
      if(NOT inc IN_LIST core_std_allowed AND NOT inc MATCHES "^Eigen/")
        violation("${f}: core/ includes <${inc}>, not one of the non-OS standard headers nor Eigen")
      endif()
    elseif(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
      set(inc "${CMAKE_MATCH_1}")
      if(inc MATCHES "^ztrack/hal/" OR inc MATCHES "(^|/)hal/")
        violation("${f}: core/ includes the hal/ header ${inc}")
      elseif(NOT inc MATCHES "^ztrack/" OR (NOT EXISTS "${ROOT}/core/include/${inc}" AND NOT EXISTS "${ROOT}/core/instances/include/${inc}"))
        violation("${f}: core/ includes \"${inc}\", which is not a core header")
      endif()
    endif()
  endforeach()
endforeach()

message(STATUS "${n_files} files checked, ${n_bad} violations")
if(n_bad GREATER 0)
  message(FATAL_ERROR "include rules violated")
endif()
