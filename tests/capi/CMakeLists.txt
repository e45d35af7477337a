# The C ABI test: a C99 program (strict, pedantic, warnings as errors) linked to the shared libvic.
add_executable(vic_capi_test test_capi.c)
target_link_libraries(vic_capi_test PRIVATE vic::vic m)
set_target_properties(vic_capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(vic_capi_test PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME capi.test_capi
         COMMAND vic_capi_test "${CMAKE_CURRENT_BINARY_DIR}/capi_tmp")
set_tests_properties(capi.test_capi PROPERTIES TIMEOUT 300)

# The IMU noise identification of the C ABI (vic_noise_*), from C99 likewise.
add_executable(vic_capi_noise_test test_capi_noise.c)
target_link_libraries(vic_capi_noise_test PRIVATE vic::vic m)
set_target_properties(vic_capi_noise_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(vic_capi_noise_test PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME capi.test_capi_noise
         COMMAND vic_capi_noise_test "${CMAKE_CURRENT_BINARY_DIR}/capi_noise_tmp")
set_tests_properties(capi.test_capi_noise PROPERTIES TIMEOUT 300)

# The calibration surface of the C ABI (groups, initial values, diagnostics, gates, Kalibr output),
# from C99 likewise.
add_executable(vic_capi_calibrate_test test_capi_calibrate.c)
target_link_libraries(vic_capi_calibrate_test PRIVATE vic::vic m)
set_target_properties(vic_capi_calibrate_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(vic_capi_calibrate_test PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME capi.test_capi_calibrate
         COMMAND vic_capi_calibrate_test "${CMAKE_CURRENT_BINARY_DIR}/capi_calibrate_tmp")
set_tests_properties(capi.test_capi_calibrate PROPERTIES TIMEOUT 300)

# The C++ wrapper vic.hpp (header-only, over the shared library): every handle type compiles and
# maps the C statuses to vic::StatusError.
add_executable(vic_hpp_test test_vic_hpp.cpp)
target_link_libraries(vic_hpp_test PRIVATE vic::vic)
set_target_properties(vic_hpp_test PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(vic_hpp_test PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME capi.test_vic_hpp COMMAND vic_hpp_test "${CMAKE_CURRENT_BINARY_DIR}/vic_hpp_tmp")
set_tests_properties(capi.test_vic_hpp PROPERTIES TIMEOUT 300)

# The diagnosis of the C ABI (vic_diagnose, vic_diagnosis_*), from C99 likewise.
add_executable(vic_capi_diagnose_test test_capi_diagnose.c)
target_link_libraries(vic_capi_diagnose_test PRIVATE vic::vic m)
set_target_properties(vic_capi_diagnose_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(vic_capi_diagnose_test PRIVATE -Wall -Wextra -pedantic -Werror)
add_test(NAME capi.test_capi_diagnose
         COMMAND vic_capi_diagnose_test "${CMAKE_CURRENT_BINARY_DIR}/capi_diagnose_tmp")
set_tests_properties(capi.test_capi_diagnose PROPERTIES TIMEOUT 300)
