ztrack_add_cpputest(test_hal SOURCES test_loopback_bus.cpp LIBS ztrack_hal LABELS hal)
