# The replay page in headless Chromium (label browser): see replay_page_test.py. Skipped (exit 77)
# where chromium is not installed; screenshots are kept in Testing/browser/ of the build tree.
add_test(NAME browser.replay_page
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_page_test.py
                 --fingerbench $<TARGET_FILE:fingerbench>
                 --out ${PROJECT_BINARY_DIR}/Testing/browser
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(browser.replay_page PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                     TIMEOUT 300)

# The sweep report as a browser shows it (label browser): report.html of a small sweep of fake
# trials rendered in headless Chromium at 1400 and 800 px; every image loads, nothing but a
# table's scroll box is wider than the window, no cell wraps over three lines, the figures come
# before the tables. Skips (exit 77) with the reason when chromium is not installed.
if(TARGET fingerbench)
  add_test(NAME report_in_chromium
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_in_chromium.py
                   --fingerbench $<TARGET_FILE:fingerbench>
                   --work ${PROJECT_BINARY_DIR}/test-browser-tmp)
  set_tests_properties(report_in_chromium PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endif()
