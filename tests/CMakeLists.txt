find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)

set(DOBTC_TEST_SOURCES
  quadrature_test.cpp
  observer_test.cpp
  controller_test.cpp
  metrics_test.cpp
  batch_test.cpp
  paper_presets_test.cpp
)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/problem_test.cpp)
  list(APPEND DOBTC_TEST_SOURCES problem_test.cpp)
endif()
add_executable(dobtc_tests ${DOBTC_TEST_SOURCES})
target_link_libraries(dobtc_tests PRIVATE dobtc GTest::gtest_main dobtc_warnings)
target_compile_definitions(dobtc_tests PRIVATE
  DOBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DOBTC_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
gtest_discover_tests(dobtc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
