# The dashboard in headless chromium (Debian's) driven by playwright-core (npm, setup.sh), against a real
# campaign run by the real solver.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME browser.dashboard
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard.mjs $<TARGET_FILE:fsidoe>
                   $<TARGET_FILE:fsi-solve>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(browser.dashboard PROPERTIES TIMEOUT 120 LABELS browser ENVIRONMENT "${FSIDOE_TEST_ENV}")
endif()
