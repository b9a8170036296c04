# The bad-input corpus: every file here must make `kbc validate` fail the way its expectation says
# (exit code, FILE:LINE:COL location, message), within 10 s and without crashing. See
# check_bad_inputs.sh for the case format.
add_test(NAME "bad inputs: corpus"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_inputs.sh $<TARGET_FILE:kbc_cli> ${CMAKE_CURRENT_SOURCE_DIR})
# One test for the whole corpus; each case has its own 10 s limit inside the script.
set_tests_properties("bad inputs: corpus" PROPERTIES TIMEOUT 900)
