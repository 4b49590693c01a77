# ztrack-route's library on the host (route file, message, ROUTE_STATUS, answer pick, exit
# status, the commands that need no bus), its command line, and the independent encoder
# scripts/make-route-payload against it byte for byte. The uploads themselves run in the VM
# (tests/vcan/run_route_tests.sh, vcan.routes).
if(TARGET ztrack_route_tool)
  ztrack_add_cpputest(test_route_tool SOURCES test_route_tool.cpp LIBS ztrack_route_tool LABELS route cli TIMEOUT 60)

  set(zt_expect ${PROJECT_SOURCE_DIR}/tests/sim/cli_expect.cmake)
  function(zt_route_cli name rc expect)
    list(JOIN ARGN ";" args)
    add_test(NAME cli.route_${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ztrack-route> "-DARGS=${args}" -DRC=${rc} "-DEXPECT=${expect}"
              -P ${zt_expect})
    set_tests_properties(cli.route_${name} PROPERTIES LABELS "cli;route" TIMEOUT 60)
  endfunction()
  set(zt_route_example ${PROJECT_SOURCE_DIR}/tests/route_tool/data/route_paper.json)
  zt_route_cli(no_route 2 "a route file is required")
  zt_route_cli(bad_route_id 2 "--route-id must be in [1, 65535]" ${zt_route_example} --route-id 70000)
  zt_route_cli(modes_exclusive 2 "exclude each other" --listen --payload x.hex --route-id 3)
  zt_route_cli(dry_and_hex 2 "--dry-run and --hex exclude each other" ${zt_route_example} --dry-run --hex)
  zt_route_cli(timeout_nan 2 "--timeout must be in (0, 60] s" ${zt_route_example} --timeout nan)
  zt_route_cli(unknown_option 2 "unknown option '--frobnicate'" ${zt_route_example} --frobnicate)
  zt_route_cli(missing_file 2 "route: cannot open" ${CMAKE_CURRENT_BINARY_DIR}/nope.json --hex)

  # The same route, freshness and key through ztrack-route --hex and scripts/make-route-payload
  # (python, from docs/protocol.md only): byte-identical, also with a speed profile.
  add_test(NAME route_tool.hex_matches_make_route_payload
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hex_matches_script.sh $<TARGET_FILE:ztrack-route>
            ${PROJECT_SOURCE_DIR}/scripts/make-route-payload ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(route_tool.hex_matches_make_route_payload PROPERTIES LABELS "unit;route;cli" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "hex_matches: 3 identical, 0 different")
endif()
