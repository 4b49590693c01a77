# CAN protocol: CRC, signal codec, receive checks (CppUTest), and the DBC cross-checks
# (label "dbc"): canmatrix vs the codec through the host tool ztrack-codec, and the
# generated tables vs a fresh generation from hal/dbc/ztrack.dbc.
ztrack_add_cpputest(test_can
  SOURCES test_crc8.cpp test_signal.cpp test_messages.cpp test_rx_check.cpp
  LIBS ztrack_core
  LABELS can)

add_executable(ztrack-codec ztrack_codec.cpp)
target_link_libraries(ztrack-codec PRIVATE ztrack_core)
ztrack_warnings(ztrack-codec)

# Debian's python3-canmatrix lives in /usr/bin/python3's dist-packages: prefer that interpreter.
find_program(ZTRACK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ZTRACK_PYTHON3)
  find_program(ZTRACK_PYTHON3 NAMES python3)
endif()
set(ztrack_dbc ${PROJECT_SOURCE_DIR}/hal/dbc/ztrack.dbc)
# The codec runs as a target program (through qemu-user in the aarch64 build: cmake/ZtrackEmulator.cmake).
ztrack_target_runner(zt_codec_exe ztrack-codec)
add_test(NAME dbc.codec_vs_canmatrix_double
  COMMAND ${ZTRACK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_codec_canmatrix.py ${ztrack_dbc} ${zt_codec_exe})
add_test(NAME dbc.codec_vs_canmatrix_float
  COMMAND ${ZTRACK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_codec_canmatrix.py ${ztrack_dbc} ${zt_codec_exe} --float)
set_tests_properties(dbc.codec_vs_canmatrix_double dbc.codec_vs_canmatrix_float
  PROPERTIES LABELS "dbc;can" TIMEOUT 120)
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME dbc.generated_tables_in_sync
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_tables.sh ${ZTRACK_PYTHON3}
            ${PROJECT_SOURCE_DIR}/hal/dbc/gen_tables.py ${ztrack_dbc}
            ${PROJECT_SOURCE_DIR}/core/include/ztrack/can/messages_generated.hpp)
  set_tests_properties(dbc.generated_tables_in_sync PROPERTIES LABELS "dbc;can" TIMEOUT 120)
endif()

# Range ends of the signal codec, every rx check outcome, and the vehicle node's refusals.
ztrack_add_cpputest(test_can_edges SOURCES test_can_edges.cpp LIBS ztrack_hal ztrack_core LABELS can)
