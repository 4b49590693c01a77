# The core's error values (ztrack/status.hpp): the stable names logs and CLIs print.
ztrack_add_cpputest(test_status SOURCES test_status.cpp LIBS ztrack_core LABELS unit)
