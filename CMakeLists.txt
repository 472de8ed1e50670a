cmake_minimum_required(VERSION 3.20)
project(dobtc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DOBTC_NATIVE "Compile with -march=native (experiments only; changes nothing numerically)" OFF)
# -Werror only in CI: on by default when the CI environment variable is set (.ci/run runs the
# README's own commands, so CI=true is what makes the difference).
if(DEFINED ENV{CI} AND "$ENV{CI}")
  set(_dobtc_werror_default ON)
else()
  set(_dobtc_werror_default OFF)
endif()
option(DOBTC_WERROR "Treat warnings as errors (default: on when CI is set)" ${_dobtc_werror_default})
option(DOBTC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DOBTC_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(DOBTC_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
# The fuzz build compiles toml++ into the parser (header-only) so that libFuzzer's coverage
# sees the TOML parser too, not only our reading of its tree.
option(DOBTC_TOML_HEADER_ONLY "Use toml++ header-only instead of its shared library" ${DOBTC_BUILD_FUZZERS})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED CONFIG
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)

# Warnings live on an interface target; -Werror only when asked (CI).
add_library(dobtc_warnings INTERFACE)
# clang (tsan, fuzz presets): metrics.hpp's divergence bookkeeping uses '&' on booleans on
# purpose (branch-free over the lanes, so that it vectorises).
target_compile_options(dobtc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi
  $<$<CXX_COMPILER_ID:Clang>:-Wno-bitwise-instead-of-logical>
  $<$<BOOL:${DOBTC_WERROR}>:-Werror>)

# Numerics: no multiply-add contraction, so that the scalar path, the batch path and every
# ISA clone of the batch kernel (AVX-512 / AVX2 / baseline) give bit-identical rollouts.
add_library(dobtc_numerics INTERFACE)
target_compile_options(dobtc_numerics INTERFACE -ffp-contract=off
  $<$<BOOL:${DOBTC_NATIVE}>:-march=native>)

add_library(dobtc
  src/atomic_file.cpp
  src/enums.cpp
  src/json_io.cpp
  src/metrics.cpp
  src/model.cpp
  src/disturbance.cpp
  src/gains.cpp
  src/input_file.cpp
  src/problem.cpp
  src/rollout.cpp
  src/batch.cpp
  src/stability.cpp
  src/search_space.cpp
  src/objective.cpp
  src/tuner.cpp
  src/evaluation_journal.cpp
  src/output_set.cpp
  src/nlopt_driver.cpp
  src/ceres_refine.cpp
  src/report/report.cpp
  src/report/gnuplot.cpp
  src/report/kernel_section.cpp
  src/report/quadrature_section.cpp
  src/report/reproduction_section.cpp
  src/report/tuning_section.cpp
  src/report/algorithms_section.cpp
  src/report/machine_section.cpp
)
# The benchmark report's machine section prints how the library was built (dobtc bench).
string(TOUPPER "${CMAKE_BUILD_TYPE}" DOBTC_BUILD_TYPE_UPPER)
set_source_files_properties(src/report/machine_section.cpp PROPERTIES COMPILE_DEFINITIONS
  "DOBTC_CXX_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";DOBTC_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";DOBTC_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DOBTC_BUILD_TYPE_UPPER}} -ffp-contract=off $<$<BOOL:${DOBTC_NATIVE}>:-march=native> ${OpenMP_CXX_FLAGS}\"")
target_include_directories(dobtc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dobtc
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX dobtc_numerics
  PRIVATE NLopt::nlopt_cxx Ceres::ceres dobtc_warnings)
if(DOBTC_TOML_HEADER_ONLY)
  target_include_directories(dobtc PRIVATE
    $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(dobtc PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(dobtc PRIVATE tomlplusplus::tomlplusplus)
endif()

add_executable(dobtc_cli
  src/cli/main.cpp
  src/cli/simulate_command.cpp
  src/cli/tables.cpp
  src/cli/check_command.cpp
  src/cli/tune_command.cpp
  src/cli/bench_command.cpp
)
target_include_directories(dobtc_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(dobtc_cli PROPERTIES OUTPUT_NAME dobtc)
target_link_libraries(dobtc_cli PRIVATE dobtc CLI11::CLI11 dobtc_warnings)

if(DOBTC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOBTC_BUILD_TESTS OR DOBTC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(DOBTC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
