ztrack_add_cpputest(test_trajectory SOURCES test_cc_trajectory.cpp LIBS ztrack_core LABELS trajectory)
ztrack_add_cpputest(test_trajectory_closed_loop SOURCES test_closed_loop.cpp LIBS ztrack_core
                    LABELS trajectory closed_loop TIMEOUT 120)
