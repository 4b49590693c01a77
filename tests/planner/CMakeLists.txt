# Planner unit tests: Fresnel integrals, segment evaluation, CC circle, CC turns, CC-Dubins.
ztrack_add_cpputest(test_planner_fresnel SOURCES test_fresnel.cpp LIBS ztrack_core LABELS planner)
ztrack_add_cpputest(test_planner_segment_eval SOURCES test_segment_eval.cpp LIBS ztrack_core LABELS planner)
ztrack_add_cpputest(test_planner_cc_circle SOURCES test_cc_circle.cpp LIBS ztrack_core LABELS planner)
ztrack_add_cpputest(test_planner_cc_turn SOURCES test_cc_turn.cpp LIBS ztrack_core LABELS planner)
ztrack_add_cpputest(test_planner_cc_dubins SOURCES test_cc_dubins.cpp LIBS ztrack_core LABELS planner)

# Refusals and rare branches of the planner geometry (Fresnel, segments, CC turn and circle) and the analytic references.
ztrack_add_cpputest(test_planner_geometry_edges SOURCES test_geometry_edges.cpp LIBS ztrack_core LABELS planner)
