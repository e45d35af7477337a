# vic_engine: the C++ engine (every room but capi), static, linked into libvic and the unit tests.
# vic: the shared library, whose only exported symbols are the extern "C" functions of vic.h.
set(VIC_ROOMS common math models io detect sim estimate diagnose)
set(_engine_sources)
foreach(room IN LISTS VIC_ROOMS)
  file(GLOB _room_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp")
  list(APPEND _engine_sources ${_room_sources})
endforeach()

add_library(vic_engine STATIC ${_engine_sources})
target_include_directories(vic_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(vic_engine PUBLIC
  Eigen3::Eigen SuiteSparse::SPQR SuiteSparse::CHOLMOD
  ${OpenCV_LIBS} apriltag::apriltag yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(vic_engine PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(vic_engine PRIVATE -Wall -Wextra -Wno-unused-parameter)

file(GLOB _capi_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/capi/*.cpp")
add_library(vic SHARED ${_capi_sources})
add_library(vic::vic ALIAS vic)
target_include_directories(vic PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vic PRIVATE vic_engine)
target_compile_definitions(vic PRIVATE VIC_BUILDING_LIBRARY)
target_compile_options(vic PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(vic PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS "${PROJECT_SOURCE_DIR}/cmake/vic.map")
target_link_options(vic PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/vic.map"
                                "LINKER:--no-undefined")
