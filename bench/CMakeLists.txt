# bench: sweeps, the results store, reports, the fingerbench CLI and the Google Benchmark suites.
fingerbench_module(fb_bench PUBLIC_DEPS fb_core fb_io fb_objects fb_sim fb_hw SQLite::SQLite3
                   Threads::Threads)

file(GLOB FB_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(fingerbench ${FB_CLI_SOURCES})
target_include_directories(fingerbench PRIVATE cli)
target_link_libraries(fingerbench PRIVATE fb_bench fb_validate fb_emu fingerbench_options)
target_compile_definitions(fingerbench PRIVATE FINGERBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FINGERBENCH_VERSION="${PROJECT_VERSION}")

# One Google Benchmark program per file benchmarks/<module>_<what>.cpp, linked against fb_<module>.
file(GLOB FB_BENCHMARKS CONFIGURE_DEPENDS benchmarks/*.cpp)
foreach(src ${FB_BENCHMARKS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_.*" "" module ${name})
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE fb_${module} benchmark::benchmark fingerbench_options)
endforeach()
