# Google Benchmark programs (Release build); run them by hand: build/release/tests/bench/bench_ancf
add_executable(bench_ancf bench_ancf.cc)
target_link_libraries(bench_ancf PRIVATE flexid::ancf benchmark::benchmark flexid_options)
add_executable(bench_fit bench_fit.cc)
target_link_libraries(bench_fit PRIVATE flexid::identify benchmark::benchmark flexid_options)
