cmake_minimum_required(VERSION 3.20)
project(dobtc VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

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
# The Python module (issue 20): `import dobtc` from build/python. Needs pybind11 (Debian
# pybind11-dev) and the Python headers (python3-dev); without them it is skipped with a message.
# Off in the sanitizer presets (a sanitized module needs the runtime preloaded into python).
option(DOBTC_BUILD_PYTHON "Build the Python module dobtc into build/python (pybind11)" ON)
set(DOBTC_PYTHON OFF)
if(DOBTC_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  # Debian's python3 first: numpy, matplotlib and pytest are its packages (a pyenv or venv
  # python earlier in PATH has none of them); -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(DOBTC_PYTHON ON)
    # The libraries are linked into the module (a shared object): position-independent code,
    # which changes no number (the floating-point flags are the same).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "dobtc: the Python module is not built: no pybind11 or Python headers "
                   "(apt-get install pybind11-dev python3-dev)")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED CONFIG
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
# MPI is optional (issue 19): with it, `mpirun -np N dobtc tune|pareto|simulate|check ...` spreads
# every batch's rollouts over N ranks; without it the same code builds and runs as one rank.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (no libmpi_cxx)
find_package(MPI COMPONENTS CXX QUIET)
option(DOBTC_MPI "Build with MPI (Open MPI: libopenmpi-dev): mpirun -np N dobtc ..." ${MPI_CXX_FOUND})
if(DOBTC_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "DOBTC_MPI is on but no MPI was found (apt-get install libopenmpi-dev)")
endif()

# Warnings live on an interface target; -Werror only when asked (CI).
add_library(dobtc_warnings INTERFACE)
target_compile_options(dobtc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi
  $<$<BOOL:${DOBTC_WERROR}>:-Werror>)

# Numerics: no multiply-add contraction, so that the scalar path, the batch path and every
# ISA clone of the batch kernel (AVX-512 / AVX2 / baseline) give bit-identical rollouts.
add_library(dobtc_numerics INTERFACE)
target_compile_options(dobtc_numerics INTERFACE -ffp-contract=off
  $<$<BOOL:${DOBTC_NATIVE}>:-march=native>)

# ---- The layers: each library depends only on the ones below it, and sees only their headers
# (one include root per layer, include/<layer>/dobtc/), so a file that includes a higher layer's
# header does not compile (tests/layering checks it).
#   cluster the ranks of a run: MPI, or one rank without it; bytes only    (uses nothing)
#   core    model, disturbances, quadratures, observer, controller, loop, batch, metrics, criteria
#           and both kinds' drivers (rollout, stability; vehicle_runs, vehicle_stability)
#   io      problem files, JSON forms, input and output files                  (uses core)
#   tune    objective, search space, NLopt/Ceres stages, the rollout farm  (uses io, core, cluster)
#   report  bench sections, gnuplot, machine facts, the check report            (uses tune, io, core)
#   api     one problem interface for both kinds: simulate, check, tune, pareto and their JSON
#           forms, what the CLI and the Python module both call                 (uses report..core)
#   cli     the dobtc executable: flags, help texts, exit statuses              (uses all)
#   python  the dobtc Python module (src/python)                                (uses api)
# The cluster layer in two builds with one interface (include/cluster/dobtc/cluster.hpp): on MPI
# and without it (always one rank). dobtc_cluster links the MPI one when DOBTC_MPI is on, except
# into a target whose DOBTC_CLUSTER_SERIAL property is true (dobtc-nompi, the tests' build
# without MPI); everything above the layer is compiled once for both.
foreach(kind serial mpi)
  if(kind STREQUAL "mpi" AND NOT DOBTC_MPI)
    continue()
  endif()
  add_library(dobtc_cluster_${kind} src/cluster/node.cpp src/cluster/cluster_${kind}.cpp)
  target_include_directories(dobtc_cluster_${kind} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/cluster>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(dobtc_cluster_${kind} PRIVATE dobtc_warnings)
endforeach()
if(DOBTC_MPI)
  target_link_libraries(dobtc_cluster_mpi PUBLIC MPI::MPI_CXX)
endif()
add_library(dobtc_cluster INTERFACE)
target_include_directories(dobtc_cluster INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/cluster> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(DOBTC_MPI)
  target_link_libraries(dobtc_cluster INTERFACE
    $<IF:$<BOOL:$<TARGET_PROPERTY:DOBTC_CLUSTER_SERIAL>>,$<TARGET_NAME:dobtc_cluster_serial>,$<TARGET_NAME:dobtc_cluster_mpi>>)
else()
  target_link_libraries(dobtc_cluster INTERFACE dobtc_cluster_serial)
endif()

add_library(dobtc_core
  src/core/enums.cpp
  src/core/format.cpp
  src/core/metrics.cpp
  src/core/model.cpp
  src/core/disturbance.cpp
  src/core/gains.cpp
  src/core/rollout.cpp
  src/core/batch.cpp
  src/core/vehicle_system.cpp
  src/core/vehicle_rollout.cpp
  src/core/vehicle_batch.cpp
  src/core/stability.cpp
  src/core/sampled_loop.cpp
  src/core/simulation.cpp
  src/core/vehicle_case.cpp
  src/core/vehicle_runs.cpp
  src/core/vehicle_stability.cpp
)
target_include_directories(dobtc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/core> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobtc_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX dobtc_numerics
  PRIVATE dobtc_warnings)

add_library(dobtc_io
  src/io/atomic_file.cpp
  src/io/input_file.cpp
  src/io/output_set.cpp
  src/io/json_io.cpp
  src/io/problem.cpp
  src/io/problem_reader.cpp
  src/io/vehicle_problem.cpp
  src/io/vehicle_json.cpp
)
target_include_directories(dobtc_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/io> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobtc_io
  PUBLIC dobtc_core nlohmann_json::nlohmann_json
  PRIVATE dobtc_warnings)
if(DOBTC_TOML_HEADER_ONLY)
  target_include_directories(dobtc_io PRIVATE
    $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(dobtc_io PRIVATE TOML_HEADER_ONLY=1)
  if(DOBTC_BUILD_FUZZERS)
    # toml++ 3.3.0's parse_key() asserts (TOML_ASSERT_ASSUME) on "[" followed by a newline,
    # which its own error path then reports properly; Debian's library (GCC, NDEBUG,
    # TOML_ASSUME a no-op) ships that behaviour, so the fuzz build fuzzes it with toml++'s
    # asserts off (in every file of the layer that includes toml++: one definition).
    # (A compile option, not a definition: CMake drops function-style definitions.)
    target_compile_options(dobtc_io PRIVATE "-DTOML_ASSERT(expr)=static_assert(true)")
  endif()
else()
  target_link_libraries(dobtc_io PRIVATE tomlplusplus::tomlplusplus)
endif()

add_library(dobtc_tune
  src/tune/search_space.cpp
  src/tune/objective.cpp
  src/tune/tuner.cpp
  src/tune/evaluation_journal.cpp
  src/tune/pareto.cpp
  src/tune/vehicle_objective.cpp
  src/tune/nlopt_driver.cpp
  src/tune/gather_scatter.cpp
  src/tune/ceres_refine.cpp
  src/tune/holdout.cpp
  src/tune/rollout_farm.cpp
)
target_include_directories(dobtc_tune PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/tune> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobtc_tune
  PUBLIC dobtc_io
  PRIVATE NLopt::nlopt_cxx Ceres::ceres dobtc_cluster dobtc_warnings)

add_library(dobtc_report
  src/report/report.cpp
  src/report/check_report.cpp
  src/report/criterion_notes.cpp
  src/report/vehicle_notes.cpp
  src/report/gnuplot.cpp
  src/report/gnuplot_text.cpp
  src/report/kernel_section.cpp
  src/report/scaling_section.cpp
  src/report/quadrature_section.cpp
  src/report/reproduction_section.cpp
  src/report/tuning_section.cpp
  src/report/algorithms_section.cpp
  src/report/pareto_section.cpp
  src/report/vehicle_section.cpp
  src/report/vehicle_throughput.cpp
  src/report/vehicle_paper_gains.cpp
  src/report/vehicle_tuning.cpp
  src/report/flight_section.cpp
  src/report/flight_noise.cpp
  src/report/flight_allocation.cpp
  src/report/flight_boundary.cpp
  src/report/flight_speed.cpp
  src/report/machine_section.cpp
)
# The vehicle batch kernel's lane-wise sqrt (rotor speeds) vectorises only without errno;
# sqrt is correctly rounded either way, so this changes no number.
set_source_files_properties(src/core/vehicle_batch.cpp src/core/batch.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# The asan preset: the vehicle batch kernel is one very large function of packs; at -O1 gcc 12's
# UBSan instrumentation of vehicle_batch.cpp takes about 9 minutes of one core (ASan alone about
# 3, -O0 with both under 2; the channel kernel's batch.cpp 15 s), most of CI's asan build. With
# DOBTC_SANITIZER_KERNELS_O0 it is compiled at -O0: the same checks, slower to run.
option(DOBTC_SANITIZER_KERNELS_O0 "Compile the vehicle batch kernel at -O0 (asan preset: compile time)" OFF)
if(DOBTC_SANITIZER_KERNELS_O0)
  set_source_files_properties(src/core/vehicle_batch.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-O0")
endif()
# The benchmark report's machine section prints how the library was built (dobtc bench).
string(TOUPPER "${CMAKE_BUILD_TYPE}" DOBTC_BUILD_TYPE_UPPER)
set_source_files_properties(src/report/machine_section.cpp PROPERTIES COMPILE_DEFINITIONS
  "DOBTC_CXX_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";DOBTC_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";DOBTC_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DOBTC_BUILD_TYPE_UPPER}} -ffp-contract=off $<$<BOOL:${DOBTC_NATIVE}>:-march=native> ${OpenMP_CXX_FLAGS}\"")
target_include_directories(dobtc_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/report> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobtc_report
  PUBLIC dobtc_tune
  PRIVATE dobtc_warnings)

add_library(dobtc_api
  src/api/tune_job.cpp
  src/api/channel_tune_job.cpp
  src/api/vehicle_tune_job.cpp
  src/api/front_kind.cpp
  src/api/simulate_json.cpp
  src/api/vehicle_check_json.cpp
  src/api/problem_api.cpp
  src/api/channel_problem_api.cpp
  src/api/vehicle_problem_api.cpp
  src/api/terminal_tables.cpp
  src/api/trajectory_csv.cpp
  src/api/streamed_json.cpp
)
target_include_directories(dobtc_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/api> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobtc_api
  PUBLIC dobtc_report
  PRIVATE dobtc_cluster dobtc_warnings)

# Everything below the CLI, for the tests and benchmarks.
add_library(dobtc INTERFACE)
target_link_libraries(dobtc INTERFACE dobtc_api dobtc_report dobtc_tune dobtc_io dobtc_core
  dobtc_cluster)

# The CLI's objects, linked twice: into dobtc (MPI when DOBTC_MPI) and into dobtc-nompi (the
# cluster layer without MPI: what a machine without MPI builds; the tests run it too).
add_library(dobtc_cli_objects OBJECT
  src/cli/main.cpp
  src/cli/cluster_run.cpp
  src/cli/simulate_command.cpp
  src/cli/check_command.cpp
  src/cli/tune_command.cpp
  src/cli/search_run.cpp
  src/cli/pareto_command.cpp
  src/cli/bench_command.cpp
)
target_link_libraries(dobtc_cli_objects PUBLIC dobtc_api dobtc_report dobtc_cluster CLI11::CLI11
  PRIVATE dobtc_warnings)
add_executable(dobtc_cli $<TARGET_OBJECTS:dobtc_cli_objects>)
set_target_properties(dobtc_cli PROPERTIES OUTPUT_NAME dobtc)
target_link_libraries(dobtc_cli PRIVATE dobtc_cli_objects)
add_executable(dobtc_cli_nompi $<TARGET_OBJECTS:dobtc_cli_objects>)
set_target_properties(dobtc_cli_nompi PROPERTIES OUTPUT_NAME dobtc-nompi DOBTC_CLUSTER_SERIAL ON)
target_link_libraries(dobtc_cli_nompi PRIVATE dobtc_cli_objects)

# The Python module: build/python/dobtc.<abi>.so, on the one-rank cluster layer (a Python
# process is not an MPI rank).
if(DOBTC_PYTHON)
  pybind11_add_module(dobtc_python MODULE NO_EXTRAS src/python/dobtc_module.cpp)
  set_target_properties(dobtc_python PROPERTIES OUTPUT_NAME dobtc DOBTC_CLUSTER_SERIAL ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(dobtc_python PRIVATE dobtc_api dobtc_cluster dobtc_warnings)
  target_compile_definitions(dobtc_python PRIVATE DOBTC_VERSION="${PROJECT_VERSION}")
endif()

# ---- Install (issue 20): cmake --install build --prefix P puts the executable in P/bin, the
# libraries in P/lib, every layer's headers in P/include/dobtc (one root, as the build's
# #include "dobtc/x.hpp"), the CMake package P/lib/cmake/dobtc (find_package(dobtc): the
# target dobtc::dobtc_api and the layers below it) and the Python module in
# P/${DOBTC_PYTHON_INSTALL_DIR}.
include(CMakePackageConfigHelpers)
set(DOBTC_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python module, under the prefix")
set(_dobtc_exported dobtc_warnings dobtc_numerics dobtc_cluster dobtc_cluster_serial dobtc_core
    dobtc_io dobtc_tune dobtc_report dobtc_api dobtc)
if(DOBTC_MPI)
  list(APPEND _dobtc_exported dobtc_cluster_mpi)
endif()
install(TARGETS dobtc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${_dobtc_exported} EXPORT dobtcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer cluster core io tune report api)
  install(DIRECTORY include/${layer}/dobtc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT dobtcTargets NAMESPACE dobtc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dobtc)
configure_package_config_file(src/dobtcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dobtcConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dobtc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dobtcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dobtcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dobtcConfigVersion.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dobtc)
if(DOBTC_PYTHON)
  install(TARGETS dobtc_python LIBRARY DESTINATION ${DOBTC_PYTHON_INSTALL_DIR})
endif()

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
