# The control core: header-first, freestanding C++17 (standard library and Eigen only).
add_library(ztrack_core INTERFACE)
add_library(ztrack::core ALIAS ztrack_core)
target_include_directories(ztrack_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_core INTERFACE Eigen3::Eigen)
# Fixed-size Eigen only: make any hidden dynamic allocation a compile error path.
target_compile_definitions(ztrack_core INTERFACE EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE)

# Explicit instantiations of the product controller for the host programs (core/instances).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_subdirectory(instances)
endif()
