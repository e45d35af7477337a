# Installs libvic, its headers, the exported CMake package vic::vic and vic.pc.
include(CMakePackageConfigHelpers)

install(TARGETS vic EXPORT vicTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/vic/vic.h include/vic/vic.hpp include/vic/vic_version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vic)
install(EXPORT vicTargets NAMESPACE vic:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vic)

configure_package_config_file(cmake/vicConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vicConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vic)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vicConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vicConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vicConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vic)

# vic.pc locates the prefix relative to itself, so it stays right under `cmake --install --prefix`.
file(RELATIVE_PATH VIC_PC_RELATIVE_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" VIC_PC_RELATIVE_PREFIX "${VIC_PC_RELATIVE_PREFIX}")
configure_file(cmake/vic.pc.in ${CMAKE_CURRENT_BINARY_DIR}/vic.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vic.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
