# Benchmarks: each bench_*.cpp is an executable that prints its figures (never a pass/fail test).
# `cmake --build build --target bench` builds and runs them all.
file(GLOB _bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
set(_bench_targets)
foreach(src IN LISTS _bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vic_engine)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/common")
  target_compile_definitions(${name} PRIVATE
    VIC_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  list(APPEND _bench_targets ${name})
endforeach()
# bench_end_to_end.py drives the command line from images to result (Kalibr's bar, README).
if(_bench_targets)
  set(_bench_commands)
  foreach(t IN LISTS _bench_targets)
    list(APPEND _bench_commands COMMAND $<TARGET_FILE:${t}>)
  endforeach()
  if(TARGET vic_cli)
    list(APPEND _bench_commands COMMAND /usr/bin/python3
         ${CMAKE_CURRENT_SOURCE_DIR}/bench_end_to_end.py $<TARGET_FILE:vic_cli>)
    list(APPEND _bench_targets vic_cli)
  endif()
  add_custom_target(bench ${_bench_commands} DEPENDS ${_bench_targets} USES_TERMINAL
    COMMENT "Running vic benchmarks")
endif()
