ztrack_add_cpputest(test_math SOURCES test_scalar.cpp LIBS ztrack_core)
