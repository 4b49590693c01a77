# Simulator: unit tests of the plant and the scenario loader, closed-loop figures on the
# shipped scenarios (label sim), and tests driving the ztrack-sim binary (label cli).
ztrack_add_cpputest(test_sim
  SOURCES test_plant.cpp test_scenario.cpp test_closed_loop.cpp test_ecu_config_agreement.cpp
          test_profile_runs.cpp test_cusp_runs.cpp test_actuator_dynamics.cpp
  LIBS ztrack_sim
  LABELS sim
  TIMEOUT 600)
target_compile_definitions(test_sim PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The fixed-point application on the paper and profile scenarios next to double and float
# (issue 14: steady-state error <= 1 mm, settle time within 5 % of double's).
ztrack_add_cpputest(test_sim_fixed SOURCES test_fixed_scenarios.cpp LIBS ztrack_sim LABELS sim TIMEOUT 600)
target_compile_definitions(test_sim_fixed PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ztrack-sim as a command (through the emulator when cross-compiled: cmake/ZtrackEmulator.cmake).
ztrack_target_runner(zt_sim_exe ztrack-sim)

# ztrack-sim on invalid scenario files: the message names the field, exit code 2.
set(zt_inv ${CMAKE_CURRENT_SOURCE_DIR}/invalid)
# (Messages are matched as plain substrings; square brackets are left out because CMake
# lists treat them specially.)
function(zt_cli_invalid name expect)
  set(second "")
  if(ARGC GREATER 2)
    set(second "-DEXPECT2=${ARGV2}")
  endif()
  add_test(NAME sim.cli.invalid.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
      "-DARGS=run;${zt_inv}/${name}.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/${name};--no-plots"
      -DRC=2 "-DEXPECT=${expect}" ${second} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
  set_tests_properties(sim.cli.invalid.${name} PROPERTIES LABELS "cli;sim" TIMEOUT 60)
endfunction()
zt_cli_invalid(missing_speed "scenario: trajectory.speed_m_s is missing")
zt_cli_invalid(speed_wrong_type "scenario: trajectory.speed_m_s must be a number")
zt_cli_invalid(speed_zero "scenario: trajectory.speed_m_s must be > 0")
zt_cli_invalid(speed_negative "scenario: trajectory.speed_m_s must be > 0")
zt_cli_invalid(eps_zero "scenario: controller.eps_m must be > 0")
zt_cli_invalid(one_waypoint "scenario: trajectory.waypoints must have at least 2 waypoints")
zt_cli_invalid(bad_waypoint "scenario: trajectory.waypoints" "(3 finite numbers)")
zt_cli_invalid(steer_limit "scenario: vehicle.max_steer_rad must be in (0, 1.2")
zt_cli_invalid(kappa_negative "scenario: trajectory.kappa_max_per_m must be in (0, 10")
zt_cli_invalid(unknown_controller "scenario: controller.type must be one of zero_error_eps, plain_eps, pure_pursuit, stanley (got \"lqr\")")
zt_cli_invalid(rate_zero "scenario: controller.rate_hz must be in ")
zt_cli_invalid(missing_vehicle "scenario: vehicle is missing")
zt_cli_invalid(bool_speed "scenario: initial_state.v_m_s must be a number")
zt_cli_invalid(bad_discretisation "scenario: controller.discretisation must be \"zoh\" or \"midpoint\"")
zt_cli_invalid(not_json "scenario: not valid JSON")
zt_cli_invalid(profile_missing_jerk "scenario: trajectory.profile.jerk_max_m_s3 is missing")
zt_cli_invalid(profile_v_start_range "scenario: trajectory.profile.v_start_m_s must be in")
zt_cli_invalid(bad_planner "scenario: trajectory.planner must be \"cc_dubins\" or \"cc_reeds_shepp\" (got \"reeds_shepp\")")
zt_cli_invalid(reeds_shepp_without_profile "scenario: trajectory.planner \"cc_reeds_shepp\" needs trajectory.profile")
add_test(NAME sim.cli.missing_file
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=run;${zt_inv}/does_not_exist.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/nofile;--no-plots"
    -DRC=2 "-DEXPECT=scenario: cannot open" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.bad_usage
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe} "-DARGS=run;${PROJECT_SOURCE_DIR}/scenarios/paper.json"
    -DRC=2 "-DEXPECT=missing --out DIR" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.bad_controller_flag
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=run;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/flag;--controller;lqr"
    -DRC=2 "-DEXPECT=--controller must be one of" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.bad_rate_flag
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=run;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/rate;--rate;0"
    -DRC=2 "-DEXPECT=--rate must be in" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.nan_sweep_rate
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=sweep;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/rates;--rates;10,nan;--no-plots"
    -DRC=2 "-DEXPECT=--rates must be numbers in" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.negative_seed
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=run;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_out/seed;--seed;-1"
    -DRC=2 "-DEXPECT=--seed must be a non-negative integer" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
set_tests_properties(sim.cli.missing_file sim.cli.bad_usage sim.cli.bad_controller_flag sim.cli.bad_rate_flag
  sim.cli.nan_sweep_rate sim.cli.negative_seed PROPERTIES LABELS "cli;sim" TIMEOUT 60)

# Same seed, same log byte for byte (noise on: slalom.json has measurement noise).
add_test(NAME sim.cli.same_seed_same_log
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/slalom.json
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/seed_out -P ${CMAKE_CURRENT_SOURCE_DIR}/same_seed.cmake)
set_tests_properties(sim.cli.same_seed_same_log PROPERTIES LABELS "cli;sim" TIMEOUT 120)

# run writes log.csv and summary.json; the vehicle subcommand answers.
add_test(NAME sim.cli.run_writes_outputs
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/straight.json
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/run_out -P ${CMAKE_CURRENT_SOURCE_DIR}/run_outputs.cmake)
set_tests_properties(sim.cli.run_writes_outputs PROPERTIES LABELS "cli;sim" TIMEOUT 120)

# The shipped ECU configuration agrees with its scenario; a differing one is named (exit 2),
# and ztrack-sim sitl refuses a pair that describes different runs.
add_test(NAME sim.cli.paper_ecu_config_agrees
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=ecu-config;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--check;${PROJECT_SOURCE_DIR}/config/ecu/paper.json"
    -DRC=0 "-DEXPECT=" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.ecu_config_disagrees
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=ecu-config;${PROJECT_SOURCE_DIR}/scenarios/slalom.json;--check;${PROJECT_SOURCE_DIR}/config/ecu/paper.json"
    -DRC=2 "-DEXPECT=differs from scenario" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME sim.cli.sitl_refuses_different_runs
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=sitl;--config;${PROJECT_SOURCE_DIR}/config/ecu/paper.json;--scenario;${PROJECT_SOURCE_DIR}/scenarios/straight.json"
    -DRC=2 "-DEXPECT=describe different runs" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
set_tests_properties(sim.cli.paper_ecu_config_agrees sim.cli.ecu_config_disagrees sim.cli.sitl_refuses_different_runs
  PROPERTIES LABELS "cli;sim" TIMEOUT 60)

# ztrack-sim sitl in real time, 1 s of tracking: the ECU program's task engages the
# simulated vehicle over the loopback bus, stops through the safe stop, exit 0.
add_test(NAME sim.cli.sitl_engages_and_stops
  COMMAND ${CMAKE_COMMAND} -DEXE=${zt_sim_exe}
    "-DARGS=sitl;--config;${PROJECT_SOURCE_DIR}/config/ecu/paper.json;--scenario;${PROJECT_SOURCE_DIR}/scenarios/paper.json;--duration;1"
    -DRC=0 "-DEXPECT=READY -> TRACKING" "-DEXPECT2=TRACKING -> SAFE_STOP (reason SHUTDOWN" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
set_tests_properties(sim.cli.sitl_engages_and_stops PROPERTIES LABELS "cli;sim" TIMEOUT 60)
