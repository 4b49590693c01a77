# The core's one closed loop (core/include/ztrack/loop/): the loop's order and timing,
# its stop on a non-finite plant, the bracketing adapter, and the bicycle plant in float
# and double (the plant's limits and lag are pinned through sim::Plant in tests/sim).
ztrack_add_cpputest(test_loop SOURCES test_closed_loop.cpp test_bicycle_plant.cpp LIBS ztrack_core LABELS loop)

# No heap in the loop, the product controller and the plant (plain program with the shared allocation counter).
ztrack_add_no_alloc_test(loop.no_alloc TARGET test_loop_no_alloc SOURCE test_loop_no_alloc.cpp
  LIBS ztrack_core LABELS unit loop)

# The bicycle plant's parameter checks, end stops and gear conditions (loop/bicycle_plant.hpp).
ztrack_add_cpputest(test_loop_plant_edges SOURCES test_bicycle_plant_edges.cpp LIBS ztrack_core LABELS loop)
