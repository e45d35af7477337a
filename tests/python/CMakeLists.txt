# The Python tests (bindings/python/tests, pytest), two ways:
# - python.pip_install: a fresh venv, `pip install .[test]` from the source tree (scikit-build-core
#   builds libvic, the CLI and the module; ccache serves the engine), then the whole suite against the
#   installed package and its `vic` console entry. Needs PyPI for the build and test requirements.
# - python.pytest (with -DVIC_BUILD_PYTHON=ON): the suite against this build tree's module, for a quick
#   loop without pip; tests whose packages (matplotlib, rosbags) are missing are skipped.
# Neither runs under the sanitizers (a Python interpreter does not load an ASan-built module).
find_program(VIC_BASH bash)
set(VIC_VENV_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 (with venv) for the pip install test")
if(VIC_BASH)
  add_test(NAME python.pip_install
    COMMAND ${VIC_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh
            ${VIC_VENV_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 2400 LABELS no-sanitizer PROCESSORS 2)
endif()

if(TARGET vic_python AND TARGET vic_cli)
  set(VIC_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with numpy, PyYAML and pytest for the tests")
  add_test(NAME python.pytest
    COMMAND ${VIC_TEST_PYTHON} -m pytest -q -p no:cacheprovider
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_pytest ${PROJECT_SOURCE_DIR}/bindings/python/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VIC_CLI=$<TARGET_FILE:vic_cli>"
    TIMEOUT 900 LABELS no-sanitizer)
endif()
