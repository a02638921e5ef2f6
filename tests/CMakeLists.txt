# One GoogleTest executable per module folder: tests/<module>/*.cpp -> test_<module>, linked
# against that module's library only, so a module's tests build without the modules above it.
foreach(module core io objects sim hw emu bench validate)
  file(GLOB sources CONFIGURE_DEPENDS ${module}/*.cpp)
  if(sources)
    add_executable(test_${module} ${sources})
    target_link_libraries(test_${module} PRIVATE fb_${module} GTest::gtest GTest::gtest_main
                          fingerbench_options)
    target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(test_${module} PRIVATE
      FINGERBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FINGERBENCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # Some tests drive the fingerbench executable end to end.
    if(module MATCHES "^(io|sim|hw|emu|bench|validate)$")
      add_dependencies(test_${module} fingerbench)
    endif()
    gtest_discover_tests(test_${module} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                         PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The hardware path links no physics library (hw/no_physics.cmake).
include(hw/no_physics.cmake)

# The kernel-CAN test (boots a kernel under qemu where the host has no CAN); label kernel-can.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/qemu/CMakeLists.txt)
  add_subdirectory(qemu)
endif()

# The Slurm test (a real munged, slurmctld and slurmd on localhost); label slurm.
add_subdirectory(slurm)

# The install test (cmake --install into a temporary prefix); label install.
add_subdirectory(install)

# Tests of cmake/*.cmake scripts (the build-time git revision); label cmake.
add_subdirectory(cmake)
# The replay page and the sweep report rendered in headless Chromium; label browser.
add_subdirectory(browser)
