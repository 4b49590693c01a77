# ztrack_route_tool: the planner side of route uploads for ztrack-route (docs/routes-tool.md):
# the route file, the secured message, the kernel ISO-TP sender, ROUTE_STATUS and the pick
# of the answer, one command. Host code (Linux sockets, mbedTLS through the SecOC backends).
add_library(ztrack_route_tool STATIC
  src/route_file.cpp
  src/route_status.cpp
  src/route_message.cpp
  src/isotp_sender.cpp
  src/route_upload.cpp
  src/route_command.cpp)
target_include_directories(ztrack_route_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_route_tool PUBLIC ztrack_core ztrack_hal ztrack_platform_linux ztrack_platform_linux_secoc
  ztrack_ecu_config)
ztrack_warnings(ztrack_route_tool)
