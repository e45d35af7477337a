# Unit tests (gtest, against the engine), the C ABI test (compiled as C99), CLI end-to-end tests
# and the install/consumer test. Every test is registered with ctest.
include(GoogleTest)

file(GLOB _unit_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
add_executable(vic_unit_tests ${_unit_sources})
target_link_libraries(vic_unit_tests PRIVATE vic_engine GTest::gtest GTest::gtest_main)
# tests/common: the simulated setups that unit tests and benchmarks share.
target_include_directories(vic_unit_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/common")
target_compile_definitions(vic_unit_tests PRIVATE
  VIC_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(vic_unit_tests DISCOVERY_TIMEOUT 120
  PROPERTIES ENVIRONMENT "VIC_SHARED_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")

set(_test_dirs capi cli consumer python)
if(VIC_BUILD_BENCHMARKS)
  list(APPEND _test_dirs bench)
endif()
foreach(dir ${_test_dirs})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
