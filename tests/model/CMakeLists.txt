ztrack_add_cpputest(test_model SOURCES test_models.cpp test_rk4.cpp LIBS ztrack_core)
