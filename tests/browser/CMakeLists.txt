# The replay page in headless Chromium (label browser): see replay_page_test.py. Skipped (exit 77)
# where chromium is not installed; screenshots are kept in Testing/browser/ of the build tree.
add_test(NAME browser.replay_page
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_page_test.py
                 --fingerbench $<TARGET_FILE:fingerbench>
                 --out ${PROJECT_BINARY_DIR}/Testing/browser
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(browser.replay_page PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                     TIMEOUT 300)
