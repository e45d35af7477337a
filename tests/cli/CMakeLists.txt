# End-to-end tests of the `vic` command line, in Python 3 with pytest (numpy, PyYAML; Debian's
# python3-numpy, python3-yaml, python3-pytest). The binary under test comes in the env var VIC_CLI.
if(NOT TARGET vic_cli)
  return()
endif()
set(VIC_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python 3 with numpy, PyYAML and pytest for the CLI tests")
file(GLOB _cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
# Tests that render images end to end: seconds in Release, many minutes in the Debug sanitizer build.
set(_cli_no_sanitizer_tests test_detect_end_to_end)
foreach(test_path ${_cli_tests})
  get_filename_component(test_file ${test_path} NAME_WE)
  add_test(NAME cli.${test_file}
    COMMAND ${VIC_TEST_PYTHON} -m pytest -q -p no:cacheprovider
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_${test_file}
            ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py)
  set_tests_properties(cli.${test_file} PROPERTIES
    ENVIRONMENT "VIC_CLI=$<TARGET_FILE:vic_cli>"
    TIMEOUT 600)
  if(test_file IN_LIST _cli_no_sanitizer_tests)
    set_tests_properties(cli.${test_file} PROPERTIES LABELS no-sanitizer)
  endif()
endforeach()
