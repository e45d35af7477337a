# The Python module vic._vic: pybind11 over vic.hpp (the C ABI of libvic). Two layouts:
# - `pip install .` (scikit-build-core, SKBUILD defined): the wheel's vic/ package holds _vic, libvic
#   (vic/lib/libvic.so.N) and the CLI (vic/bin/vic), all found through $ORIGIN rpaths; only the
#   install component "python" goes into the wheel.
# - a plain CMake build with -DVIC_BUILD_PYTHON=ON: the package is assembled in
#   ${CMAKE_BINARY_DIR}/python/vic (sources copied, _vic built there) so that the pytest suite runs
#   with PYTHONPATH=${CMAKE_BINARY_DIR}/python and no pip.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG QUIET)
vic_require(pybind11_FOUND "pybind11" pybind11-dev)

file(GLOB _binding_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(vic_python MODULE ${_binding_sources})
target_link_libraries(vic_python PRIVATE vic::vic)
target_compile_options(vic_python PRIVATE -Wall -Wextra)
set_target_properties(vic_python PROPERTIES OUTPUT_NAME _vic)

if(SKBUILD)
  set_target_properties(vic_python PROPERTIES INSTALL_RPATH "$ORIGIN/lib")
  install(TARGETS vic_python LIBRARY DESTINATION vic COMPONENT python)
  # The real file under its SONAME (a wheel cannot hold symlinks).
  install(FILES "$<TARGET_FILE:vic>" DESTINATION vic/lib
          RENAME "libvic.so.${PROJECT_VERSION_MAJOR}" COMPONENT python)
  if(TARGET vic_cli)
    # tools/vic's INSTALL_RPATH $ORIGIN/../lib finds vic/lib/libvic.so.N from vic/bin.
    install(TARGETS vic_cli RUNTIME DESTINATION vic/bin COMPONENT python)
  endif()
else()
  set(VIC_PYTHON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/python/vic")
  set_target_properties(vic_python PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${VIC_PYTHON_PACKAGE_DIR}")
  file(GLOB _package_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vic/*")
  set(_copied)
  foreach(source IN LISTS _package_files)
    get_filename_component(name "${source}" NAME)
    add_custom_command(OUTPUT "${VIC_PYTHON_PACKAGE_DIR}/${name}"
      COMMAND ${CMAKE_COMMAND} -E copy_if_different "${source}" "${VIC_PYTHON_PACKAGE_DIR}/${name}"
      DEPENDS "${source}" VERBATIM)
    list(APPEND _copied "${VIC_PYTHON_PACKAGE_DIR}/${name}")
  endforeach()
  add_custom_target(vic_python_package ALL DEPENDS ${_copied})
  add_dependencies(vic_python vic_python_package)
endif()
