# The command-line library of the programs (platform/linux/cli) and the programs'
# rejection of bad arguments (exit 2, message naming the flag; label cli).
ztrack_add_cpputest(test_cli SOURCES test_cli.cpp LIBS ztrack_cli LABELS unit cli TIMEOUT 60)

ztrack_target_runner(zt_ecu_exe ztrack-ecu)
ztrack_target_runner(zt_sim_exe2 ztrack-sim)
set(zt_expect ${PROJECT_SOURCE_DIR}/tests/sim/cli_expect.cmake)
set(zt_paper_cfg ${PROJECT_SOURCE_DIR}/config/ecu/paper.json)
set(zt_paper ${PROJECT_SOURCE_DIR}/scenarios/paper.json)

# zt_cli_case(NAME EXE RC EXPECT ARGS...): runs EXE ARGS, expects exit RC and EXPECT in stderr.
function(zt_cli_case name exe rc expect)
  list(JOIN ARGN ";" args)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${exe} "-DARGS=${args}" -DRC=${rc} "-DEXPECT=${expect}" -P ${zt_expect})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 60)
endfunction()

# ztrack-ecu: the numbers process_cli.cpp's parse_number refused, and the removed modes
zt_cli_case(ecu_rate_nan ${zt_ecu_exe} 2 "--rate must be in [10, 10000] Hz" --config ${zt_paper_cfg} --can vcan0 --rate nan)
zt_cli_case(ecu_rate_inf ${zt_ecu_exe} 2 "--rate must be in [10, 10000] Hz" --config ${zt_paper_cfg} --can vcan0 --rate inf)
zt_cli_case(ecu_rate_1e300 ${zt_ecu_exe} 2 "--rate must be in [10, 10000] Hz" --config ${zt_paper_cfg} --can vcan0 --rate 1e300)
zt_cli_case(ecu_duration_1e300 ${zt_ecu_exe} 2 "--duration must be in (0, 1e9]" --config ${zt_paper_cfg} --duration 1e300)
zt_cli_case(ecu_duration_trailing ${zt_ecu_exe} 2 "--duration must be" --config ${zt_paper_cfg} --duration 10s)
zt_cli_case(ecu_error_limit_zero ${zt_ecu_exe} 2 "--error-limit must be > 0" --config ${zt_paper_cfg} --error-limit 0)
zt_cli_case(ecu_unknown_option ${zt_ecu_exe} 2 "unknown option '--frobnicate'" --config ${zt_paper_cfg} --frobnicate)
zt_cli_case(ecu_missing_value ${zt_ecu_exe} 2 "--log: missing value" --config ${zt_paper_cfg} --log)
zt_cli_case(ecu_no_config ${zt_ecu_exe} 2 "--config FILE is required" --can vcan0)
zt_cli_case(ecu_scenario_gone ${zt_ecu_exe} 2 "--scenario is gone" --can vcan0 --scenario ${zt_paper})
zt_cli_case(ecu_no_can_gone ${zt_ecu_exe} 2 "ztrack-sim sitl" --no-can --config ${zt_paper_cfg})
zt_cli_case(ecu_missing_config_file ${zt_ecu_exe} 2 "ecu-config: cannot open" --config ${CMAKE_CURRENT_BINARY_DIR}/nope.json)

# ztrack-sim vehicle / sitl: the numbers vehicle_can.cpp refused
zt_cli_case(vehicle_tick_1e300 ${zt_sim_exe2} 2 "--tick-us must be in [100, 10000]" vehicle --can vcan0 --scenario ${zt_paper} --tick-us 1e300)
zt_cli_case(vehicle_lead_nan ${zt_sim_exe2} 2 "--lead-us must be in [0, 1e6]" vehicle --can vcan0 --scenario ${zt_paper} --lead-us nan)
zt_cli_case(vehicle_duration_inf ${zt_sim_exe2} 2 "--duration must be > 0" vehicle --can vcan0 --scenario ${zt_paper} --duration inf)
zt_cli_case(vehicle_stop_negative ${zt_sim_exe2} 2 "--stop-state-at must be >= 0" vehicle --can vcan0 --scenario ${zt_paper} --stop-state-at -1)
zt_cli_case(vehicle_required ${zt_sim_exe2} 2 "--can and --scenario are required" vehicle --scenario ${zt_paper})
zt_cli_case(vehicle_unknown ${zt_sim_exe2} 2 "unknown option '--bogus'" vehicle --bogus)
zt_cli_case(sitl_required ${zt_sim_exe2} 2 "--config and --scenario are required" sitl --config ${zt_paper_cfg})
zt_cli_case(sitl_duration_nan ${zt_sim_exe2} 2 "--duration must be in (0, 1e9]" sitl --config ${zt_paper_cfg} --scenario ${zt_paper} --duration nan)
# ztrack-sim run: a sign on --seed (+ as well as -), 1e300 as a rate, an unexpected extra argument
zt_cli_case(sim_seed_plus ${zt_sim_exe2} 2 "--seed must be a non-negative integer" run ${zt_paper} --out ${CMAKE_CURRENT_BINARY_DIR}/o --seed +3)
zt_cli_case(sim_rate_1e300 ${zt_sim_exe2} 2 "--rate must be in [1, 10000] Hz" run ${zt_paper} --out ${CMAKE_CURRENT_BINARY_DIR}/o --rate 1e300)
zt_cli_case(sim_rate_inf ${zt_sim_exe2} 2 "--rate must be in [1, 10000] Hz" run ${zt_paper} --out ${CMAKE_CURRENT_BINARY_DIR}/o --rate inf)
zt_cli_case(sim_extra ${zt_sim_exe2} 2 "unexpected argument 'second.json'" run ${zt_paper} second.json --out ${CMAKE_CURRENT_BINARY_DIR}/o)
zt_cli_case(sim_unknown_subcommand ${zt_sim_exe2} 2 "unknown subcommand fly" fly)
