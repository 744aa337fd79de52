# The user documentation (README.md, docs/*.md) against the real binaries: commands and flags, campaign
# snippets, the schema's keys, relative links (check_docs.py); and the check itself against a file of
# mistakes (check_docs_test.py). Python's standard library only; no network; a few seconds.
find_program(FSIDOE_DOCS_PYTHON3 python3 HINTS /usr/bin DOC "the python3 that runs the docs check")
set(binaries --fsidoe $<TARGET_FILE:fsidoe> --fsi-solve $<TARGET_FILE:fsi-solve>)
add_test(NAME docs.check COMMAND ${FSIDOE_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${binaries}
                                 --root ${CMAKE_SOURCE_DIR})
add_test(NAME docs.check_refuses COMMAND ${FSIDOE_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_test.py
                                         ${binaries})
set_tests_properties(docs.check docs.check_refuses PROPERTIES LABELS docs TIMEOUT 120
                     ENVIRONMENT "${FSIDOE_TEST_ENV};FSIDOE_DB=;FSIDOE_PORT=")
