find_package(benchmark REQUIRED)
# Each bench/*.cpp is one Google Benchmark program: bench_<name>.
file(GLOB MIDHMI_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS MIDHMI_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE midhmi::midhmi benchmark::benchmark_main)
  target_compile_options(bench_${name} PRIVATE ${MIDHMI_WARNINGS})
endforeach()
# The console's bench reads its event stream with cpp-httplib's client.
target_link_libraries(bench_console_bench PRIVATE PkgConfig::HTTPLIB)
