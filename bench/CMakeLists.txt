find_package(benchmark 1.7 REQUIRED CONFIG)
add_executable(dobtc_kernel_bench kernel_bench.cpp)
target_link_libraries(dobtc_kernel_bench PRIVATE dobtc benchmark::benchmark dobtc_warnings)
