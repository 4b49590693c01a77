# cmake -DHEADERS="a.hpp;b.hpp" -P ZtrackCheckCoreHeaders.cmake (through ztrack_add_header_rules_test)
# Fails if one of these core headers includes an OS/heap header or names a
# forbidden facility (core rules: no OS headers, no heap, no exceptions, no RTTI).
# <cmath> and std:: math belong to math/scalar.hpp alone (math only through ztrack::m::);
# "std::atan" also covers std::atan2, "std::log" std::log1p and so on.
set(forbidden_includes iostream cstdio stdio.h chrono thread mutex unistd.h vector string
    functional memory map list deque fstream sstream cmath math.h cstdlib stdlib.h new
    exception stdexcept typeinfo)
set(forbidden_words "std::vector" "std::string" "std::function" "malloc(" " new " "throw "
    "try {" "dynamic_cast" "typeid" "std::sin" "std::cos" "std::tan" "std::asin" "std::acos"
    "std::atan" "std::exp" "std::log" "std::pow" "std::sqrt" "std::cbrt" "std::hypot"
    "std::fabs" "std::abs" "std::floor" "std::ceil" "std::round" "std::fmod" "std::isnan"
    "std::isinf" "std::isfinite" "std::copysign")
set(failed 0)
foreach(h IN LISTS HEADERS)
  if(NOT EXISTS "${h}")
    message(SEND_ERROR "${h}: missing")
    set(failed 1)
  else()
    file(READ "${h}" text)
    foreach(inc IN LISTS forbidden_includes)
      if(text MATCHES "#include <${inc}>")
        message(SEND_ERROR "${h}: includes <${inc}>")
        set(failed 1)
      endif()
    endforeach()
    foreach(w IN LISTS forbidden_words)
      string(FIND "${text}" "${w}" pos)
      if(NOT pos EQUAL -1)
        message(SEND_ERROR "${h}: uses '${w}'")
        set(failed 1)
      endif()
    endforeach()
  endif()
endforeach()
list(LENGTH HEADERS n)
message(STATUS "${n} headers checked")
if(failed)
  message(FATAL_ERROR "core header rules violated")
endif()
