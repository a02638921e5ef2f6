# Tests of the build's own CMake scripts (label cmake).
add_test(NAME git_revision_script
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/git_revision_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(git_revision_script PROPERTIES LABELS cmake TIMEOUT 60)
