ztrack_add_cpputest(test_ecu
  SOURCES test_supervisor.cpp test_actuator_limiter.cpp test_ecu_app.cpp test_ecu_closed_loop.cpp
  LIBS ztrack_hal ztrack_core
  LABELS ecu)
