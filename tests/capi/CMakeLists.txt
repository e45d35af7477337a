# The C ABI tests: each a program linked to the shared libvic, compiled strictly (-Wall -Wextra
# -pedantic -Werror; C99 without extensions for a .c source, C++17 for a .cpp one), registered as
# capi.<source name> and run with a scratch folder of its own: <source name without "test_">_tmp.
function(vic_capi_test target source)
  add_executable(${target} ${source})
  if(source MATCHES "\\.c$")
    target_link_libraries(${target} PRIVATE vic::vic m)
    set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  else()
    target_link_libraries(${target} PRIVATE vic::vic)
    set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic -Werror)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" scratch ${name})
  add_test(NAME capi.${name} COMMAND ${target} "${CMAKE_CURRENT_BINARY_DIR}/${scratch}_tmp")
  set_tests_properties(capi.${name} PROPERTIES TIMEOUT 300)
endfunction()

# The C ABI test from C99.
vic_capi_test(vic_capi_test test_capi.c)
# The IMU noise identification of the C ABI (vic_noise_*).
vic_capi_test(vic_capi_noise_test test_capi_noise.c)
# The calibration surface of the C ABI (groups, initial values, diagnostics, gates, Kalibr output).
vic_capi_test(vic_capi_calibrate_test test_capi_calibrate.c)
# The C++ wrapper vic.hpp (header-only, over the shared library): every handle type compiles and
# maps the C statuses to vic::StatusError.
vic_capi_test(vic_hpp_test test_vic_hpp.cpp)
# The diagnosis of the C ABI (vic_diagnose, vic_diagnosis_*).
vic_capi_test(vic_capi_diagnose_test test_capi_diagnose.c)
# The ekf-pem validation statistics of the C ABI (vic_result_validation*).
vic_capi_test(vic_capi_validation_test test_capi_validation.c)
