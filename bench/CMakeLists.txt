# bench: sweeps, the results store, reports, the fingerbench CLI and the Google Benchmark suites.
fingerbench_module(fb_bench PUBLIC_DEPS fb_core fb_io fb_objects fb_sim fb_hw SQLite::SQLite3
                   Threads::Threads)

# The git revision the binary is built from (provenance, --version, summary.json): regenerated
# on every build, rewritten only when it changed.
set(FB_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/fingerbench_git_revision.h)
add_custom_target(fingerbench_git_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUTPUT=${FB_REVISION_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
                  BYPRODUCTS ${FB_REVISION_HEADER}
                  COMMENT "git revision of the source tree")
add_dependencies(fb_bench fingerbench_git_revision)
target_include_directories(fb_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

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

# The replay page inlines three.js from Debian's libjs-three (never a CDN); the directory is
# found here and can be overridden at run time with FINGERBENCH_THREE_DIR.
find_path(FINGERBENCH_THREE_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(NOT FINGERBENCH_THREE_DIR)
  message(STATUS "libjs-three not found: `fingerbench view` needs FINGERBENCH_THREE_DIR at run time")
  set(FINGERBENCH_THREE_DIR_VALUE /usr/share/javascript/three)
else()
  set(FINGERBENCH_THREE_DIR_VALUE ${FINGERBENCH_THREE_DIR})
endif()
target_compile_definitions(fb_bench PRIVATE FINGERBENCH_THREE_DIR="${FINGERBENCH_THREE_DIR_VALUE}")
