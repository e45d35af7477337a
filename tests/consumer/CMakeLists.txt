# The install test: installs this build into a temporary prefix, builds tests/consumer/project
# against it with find_package(vic) and with pkg-config, runs both, and checks libvic's SONAME and
# that it exports only vic_* symbols.
find_program(VIC_READELF readelf)
find_program(VIC_NM nm)
find_program(VIC_PKG_CONFIG pkg-config)
if(NOT VIC_READELF OR NOT VIC_NM OR NOT VIC_PKG_CONFIG)
  message(WARNING "consumer test not registered: readelf, nm and pkg-config are needed (binutils, pkg-config)")
  return()
endif()
add_test(NAME consumer.install_and_use
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DREADELF=${VIC_READELF}
    -DNM=${VIC_NM}
    -DPKG_CONFIG=${VIC_PKG_CONFIG}
    -DSOVERSION=${PROJECT_VERSION_MAJOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_use.cmake)
set_tests_properties(consumer.install_and_use PROPERTIES TIMEOUT 300 LABELS no-sanitizer)
