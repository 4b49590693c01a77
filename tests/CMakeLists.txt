# Unit tests (CppUTest), one directory per area of the code they pin.
add_library(ztrack_test_main STATIC support/main.cpp)
target_link_libraries(ztrack_test_main PUBLIC CppUTest::CppUTest)
target_include_directories(ztrack_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

file(GLOB ztrack_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS ztrack_test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
