# The `vic` command line: a thin layer over vic.hpp (the C ABI), one file per subcommand.
file(GLOB _cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(vic_cli ${_cli_sources})
set_target_properties(vic_cli PROPERTIES OUTPUT_NAME vic
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(vic_cli PRIVATE vic::vic CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(vic_cli PRIVATE -Wall -Wextra)
install(TARGETS vic_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
