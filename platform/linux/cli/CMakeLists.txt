# ztrack_cli: the programs' command lines on CLI11 (header-only, Debian libcli11-dev).
find_package(CLI11 CONFIG REQUIRED)
add_library(ztrack_cli STATIC src/cli.cpp)
target_include_directories(ztrack_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_cli PUBLIC CLI11::CLI11)
ztrack_warnings(ztrack_cli)
