# The installation (cmake/install.cmake) tested as a user gets it: installed into a prefix outside the source
# and build trees, moved, used from an unrelated directory (tests/install/install_test.sh). It installs what
# the build made; it builds nothing but the small consumer project of find_package(fsidoe).
string(MD5 build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${build_hash}" 0 10 build_hash)
set(install_prefix "/tmp/fsidoe-install-${build_hash}/prefix")
set(script "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh")

add_test(NAME install.setup COMMAND ${script} setup ${CMAKE_BINARY_DIR} ${install_prefix})
add_test(NAME install.cleanup COMMAND ${script} cleanup ${CMAKE_BINARY_DIR} ${install_prefix})
add_test(NAME install.relocated COMMAND ${script} relocated ${CMAKE_BINARY_DIR} ${install_prefix} ${CMAKE_SOURCE_DIR})
add_test(NAME install.man_page COMMAND ${script} man ${CMAKE_BINARY_DIR} ${install_prefix})
add_test(NAME install.consumer COMMAND ${script} consumer ${CMAKE_BINARY_DIR} ${install_prefix} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.setup PROPERTIES FIXTURES_SETUP fsidoe_installed TIMEOUT 60)
set_tests_properties(install.cleanup PROPERTIES FIXTURES_CLEANUP fsidoe_installed TIMEOUT 30)
set_tests_properties(install.relocated install.man_page install.consumer
                     PROPERTIES FIXTURES_REQUIRED fsidoe_installed)
set_tests_properties(install.relocated PROPERTIES TIMEOUT 180 ENVIRONMENT "${FSIDOE_TEST_ENV}")
set_tests_properties(install.man_page PROPERTIES TIMEOUT 30)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 180)
set_tests_properties(install.setup install.cleanup install.relocated install.man_page install.consumer
                     PROPERTIES LABELS install)
