# Fuzzing (issue 11). Two targets, the problem parser and the gains/JSON reader:
#  - with DOBTC_BUILD_FUZZERS=ON (clang; the `fuzz` preset): libFuzzer executables
#    dobtc_fuzz_problem, dobtc_fuzz_gains (run: tests/fuzz/run_fuzzers.sh);
#  - with the tests: the same targets replayed over the saved corpus (fuzz.replay.*) by a plain
#    main, so every input that was ever interesting stays a regression test.
set(DOBTC_FUZZ_TARGETS problem gains)
if(DOBTC_BUILD_FUZZERS)
  # The input side of the library only (problem, gains, stability, the kernel; no tuner, Ceres
  # or report), so that a fuzz build compiles a third of the library.
  set(src ${PROJECT_SOURCE_DIR}/src)
  add_library(dobtc_fuzz_core STATIC
    ${src}/enums.cpp ${src}/input_file.cpp ${src}/metrics.cpp ${src}/model.cpp
    ${src}/disturbance.cpp ${src}/gains.cpp ${src}/problem.cpp ${src}/rollout.cpp
    ${src}/batch.cpp ${src}/stability.cpp ${src}/search_space.cpp)
  target_include_directories(dobtc_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${src} $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(dobtc_fuzz_core PRIVATE TOML_HEADER_ONLY=1)
  # toml++ 3.3.0's parse_key() asserts (TOML_ASSERT_ASSUME) on "[" followed by a newline, which
  # its own error path then reports properly; Debian's library (GCC, NDEBUG, TOML_ASSUME a
  # no-op) ships that behaviour, so the fuzz build fuzzes it with toml++'s asserts off.
  set_source_files_properties(${src}/problem.cpp PROPERTIES
    COMPILE_DEFINITIONS "TOML_ASSERT(expr)=static_assert(true)")
  target_link_libraries(dobtc_fuzz_core
    PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX dobtc_numerics
    PRIVATE dobtc_warnings)
  foreach(t ${DOBTC_FUZZ_TARGETS})
    add_executable(dobtc_fuzz_${t} ${t}_fuzzer.cpp)
    target_link_libraries(dobtc_fuzz_${t} PRIVATE dobtc_fuzz_core dobtc_warnings)
    target_link_options(dobtc_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
if(DOBTC_BUILD_TESTS)
  foreach(t ${DOBTC_FUZZ_TARGETS})
    add_executable(dobtc_fuzz_replay_${t} ${t}_fuzzer.cpp replay_main.cpp)
    target_link_libraries(dobtc_fuzz_replay_${t} PRIVATE dobtc dobtc_warnings)
    add_test(NAME fuzz.replay.${t}
      COMMAND dobtc_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
              ${PROJECT_SOURCE_DIR}/tests/support/hostile)
  endforeach()
endif()
