# Google Benchmark programs (Release build); run them by hand: build/release/tests/bench/bench_ancf
add_executable(bench_ancf bench_ancf.cc)
target_link_libraries(bench_ancf PRIVATE flexid::ancf benchmark::benchmark flexid_options)
add_executable(bench_tracker bench_tracker.cc)
target_link_libraries(bench_tracker PRIVATE flexid_cli flexid::tracker flexid_footage_builtin opencv_videoio benchmark::benchmark
                      flexid_options)
add_executable(bench_identify bench_identify.cc)
target_link_libraries(bench_identify PRIVATE flexid::identify benchmark::benchmark flexid_options)
add_executable(bench_plate bench_plate.cc)
target_link_libraries(bench_plate PRIVATE flexid::ancf benchmark::benchmark flexid_options)
add_executable(bench_fit bench_fit.cc)
target_link_libraries(bench_fit PRIVATE flexid::identify benchmark::benchmark flexid_options)
