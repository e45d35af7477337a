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
