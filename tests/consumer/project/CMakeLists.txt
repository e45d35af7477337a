# A minimal C program that uses an installed vic the way a user's project does.
cmake_minimum_required(VERSION 3.16)
project(vic_consumer LANGUAGES C)

find_package(vic 0 CONFIG REQUIRED)
add_executable(vic_consumer main.c)
set_target_properties(vic_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(vic_consumer PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(vic_consumer PRIVATE vic::vic)
