# The controllers: the product (app::TrackingController), the evaluation baselines (eval::),
# and the geometric steering laws the baselines use.
ztrack_add_cpputest(test_app SOURCES test_controllers.cpp test_geometric.cpp test_actuator_compensation.cpp LIBS ztrack_core LABELS app)

# Core source rules on the headers owned here.
set(_zt_inc ${PROJECT_SOURCE_DIR}/core/include/ztrack)
ztrack_add_header_rules_test(app.header_rules
  HEADERS ${_zt_inc}/app/tracking_controller.hpp ${_zt_inc}/app/control_types.hpp
    ${_zt_inc}/app/command_saturation.hpp ${_zt_inc}/app/gear_interlock.hpp ${_zt_inc}/eval/baseline_params.hpp
    ${_zt_inc}/eval/geometric_controller.hpp ${_zt_inc}/eval/pure_pursuit_controller.hpp
    ${_zt_inc}/eval/stanley_controller.hpp ${_zt_inc}/eval/any_controller.hpp
    ${PROJECT_SOURCE_DIR}/core/instances/include/ztrack/app/tracking_controller_instances.hpp
    ${_zt_inc}/control/pure_pursuit.hpp ${_zt_inc}/control/stanley.hpp
    ${_zt_inc}/control/reference_projection.hpp
  LABELS unit app)

# No heap in any controller (plain program with the shared allocation counter).
ztrack_add_no_alloc_test(app.no_alloc TARGET test_app_no_alloc SOURCE test_app_no_alloc.cpp
  LIBS ztrack_core LABELS unit app)

# Cortex-M4F compile of every controller in float (eval::AnyController): no heap, exceptions or double math.
get_target_property(_zt_app_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
ztrack_add_cortex_m_compile_check(app.cortex_m4f_build SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m_app.cpp
  OUT ${CMAKE_CURRENT_BINARY_DIR}/app_cortex_m4f.o
  INC ${PROJECT_SOURCE_DIR}/core/include SYS_INC ${_zt_app_eigen_inc}
  FORBID_DOUBLE LABELS unit app firmware)

# The product controller's refusals and degraded paths (app/tracking_controller.hpp).
ztrack_add_cpputest(test_app_tracking_edges SOURCES test_tracking_controller_edges.cpp LIBS ztrack_core LABELS app)

# Refusals and rare branches of the evaluation baselines, geometric laws and command saturation.
ztrack_add_cpputest(test_app_eval_edges SOURCES test_eval_edges.cpp LIBS ztrack_core LABELS app)
