# The Python client's tests (python/tests, pytest) against real `fsidoe serve` processes: the client with
# the fault solver's campaigns, examples/notebook.py with the real fsi-solve. Debian's python3 with
# python3-pytest, python3-pandas and python3-matplotlib (setup.sh installs them); without pytest the tests
# are skipped, saying so. HINTS: Debian's python3 before another one first on PATH (pyenv, a venv).
find_program(FSIDOE_PYTHON3 python3 HINTS /usr/bin DOC "the python3 that runs the Python client's tests")
set(python_test_env
    ${FSIDOE_TEST_ENV} PYTHONDONTWRITEBYTECODE=1 FSIDOE_TEST_FSIDOE=$<TARGET_FILE:fsidoe>
    FSIDOE_TEST_FAULT_SOLVER=$<TARGET_FILE:fsidoe-fault-solver> FSIDOE_TEST_FSI_SOLVE=$<TARGET_FILE:fsi-solve>)
foreach(test client events notebook install)
  if(FSIDOE_PYTHON3)
    add_test(NAME python.${test} COMMAND ${FSIDOE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run.py test_${test}.py)
  else()
    add_test(NAME python.${test} COMMAND ${CMAKE_COMMAND} -E echo
                                         "skipped: no python3 found when CMake configured this build")
    set_tests_properties(python.${test} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: no python3")
  endif()
  set_tests_properties(python.${test} PROPERTIES TIMEOUT 400 LABELS python SKIP_RETURN_CODE 77
                                                 ENVIRONMENT "${python_test_env}")
endforeach()
