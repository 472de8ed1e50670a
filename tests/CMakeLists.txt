find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)

set(DOBTC_TEST_SOURCES
  quadrature_test.cpp
  scalar_test.cpp
  observer_test.cpp
  controller_test.cpp
  metrics_test.cpp
  batch_test.cpp
  paper_presets_test.cpp
  problem_test.cpp
  vehicle_problem_test.cpp
  stability_test.cpp
  tuner_test.cpp
  gather_scatter_test.cpp
  pareto_test.cpp
  vehicle_kernel_test.cpp
  vehicle_reference_test.cpp
  vehicle_stability_test.cpp
  vehicle_tune_test.cpp
  vehicle_cli_test.cpp
)
add_executable(dobtc_tests ${DOBTC_TEST_SOURCES})
# toml++: tests/support/vehicle_case.hpp reads the reference cases' TOML text.
target_link_libraries(dobtc_tests PRIVATE dobtc Ceres::ceres GTest::gtest_main dobtc_warnings
  tomlplusplus::tomlplusplus)
# Tests reach the tuner's internal stages (src/tune/tune_context.hpp) to run them on analytic problems.
target_include_directories(dobtc_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/tune ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dobtc_tests PRIVATE
  DOBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dobtc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# dobtc check (tests/stability_test.cpp runs the executable too, for exact exit codes and JSON).
add_dependencies(dobtc_tests dobtc_cli)
target_compile_definitions(dobtc_tests PRIVATE DOBTC_CLI_PATH="$<TARGET_FILE:dobtc_cli>")
add_test(NAME cli.check.passing
  COMMAND $<TARGET_FILE:dobtc_cli> check tests/support/passing-check.toml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME cli.check.failing_paper_preset
  COMMAND $<TARGET_FILE:dobtc_cli> check problems/paper/roll-chirp-sgn.toml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.check.failing_paper_preset PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.check.missing_file
  COMMAND $<TARGET_FILE:dobtc_cli> check tests/support/no-such-problem.toml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.check.missing_file PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.check.json_stdout
  COMMAND $<TARGET_FILE:dobtc_cli> check tests/support/passing-check.toml --json -
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.check.json_stdout PROPERTIES
  PASS_REGULAR_EXPRESSION "\"all_hold\": true")

# dobtc bench --quick: every section present, every plot referenced exists and is non-empty.
add_test(NAME cli.bench.quick
  COMMAND ${CMAKE_COMMAND} -DDOBTC=$<TARGET_FILE:dobtc_cli> -DOUT=${CMAKE_BINARY_DIR}/bench-quick
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_report.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bench.quick PROPERTIES TIMEOUT 300 LABELS "slow")

# The layers (CMakeLists.txt): a file that includes a higher layer's header does not compile.
foreach(case "core_sees_core;dobtc_core;ok" "core_includes_io;dobtc_core;problem.hpp"
             "io_includes_tune;dobtc_io;objective.hpp"
             "tune_includes_report;dobtc_tune;report.hpp")
  list(GET case 0 name)
  list(GET case 1 target)
  list(GET case 2 expect)
  add_test(NAME layering.${name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
            "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:${target},INTERFACE_INCLUDE_DIRECTORIES>,|>"
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/layering/${name}.cpp -DEXPECT=${expect}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layer.cmake)
endforeach()
