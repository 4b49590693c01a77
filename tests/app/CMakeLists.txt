# Application step (ControlApp) and the geometric trackers it hosts.
ztrack_add_cpputest(test_app SOURCES test_control_app.cpp test_geometric.cpp LIBS ztrack_core LABELS app)
