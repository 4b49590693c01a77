# Route messages: CRC-32, the codec (core, CppUTest label route), and the SecOC-style
# authentication with the Linux backends (mbedTLS CMAC, file-backed freshness counter).
ztrack_add_cpputest(test_route SOURCES test_crc32.cpp test_route_codec.cpp LIBS ztrack_core LABELS route)
if(TARGET ztrack_platform_linux_secoc)
  ztrack_add_cpputest(test_route_secoc SOURCES test_secoc.cpp LIBS ztrack_platform_linux_secoc LABELS route platform)
endif()
# the ROUTE_RESULT value table of the DBC fragment must equal route::to_string(RouteResult)
target_compile_definitions(test_route PRIVATE
  ZTRACK_ROUTE_DBC_FRAGMENT="${PROJECT_SOURCE_DIR}/hal/dbc/route_frames.dbc.fragment")
