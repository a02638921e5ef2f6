# The install test (label install): cmake --install into a temporary prefix, then the installed
# binary finds its installed data from another working directory.
if(TARGET fingerbench)
  add_test(NAME install_and_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_and_run PROPERTIES LABELS install TIMEOUT 300)
endif()
