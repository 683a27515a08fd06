# hexapod_msgs: C++ types of every topic, generated from idl/ by fastddsgen -typeros2 at build time.
include("${PROJECT_SOURCE_DIR}/cmake/HexapodIdl.cmake")
include("${PROJECT_SOURCE_DIR}/idl/idl_files.cmake")
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

hexapod_idl_generate(hexapod_msgs_sources
  ROOT "${PROJECT_SOURCE_DIR}/idl"
  OUTPUT_DIR "${CMAKE_BINARY_DIR}/gen"
  FILES ${HEXAPOD_IDL_FILES})

# Generated code: no hexapod_warnings, and SYSTEM includes so users' warnings skip its headers.
add_library(hexapod_msgs STATIC ${hexapod_msgs_sources})
add_library(hexapod::msgs ALIAS hexapod_msgs)
set_target_properties(hexapod_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME msgs HEXAPOD_AREA msgs)
target_include_directories(hexapod_msgs SYSTEM PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/gen>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hexapod_msgs_gen>")
target_link_libraries(hexapod_msgs PUBLIC fastrtps fastcdr)
install(TARGETS hexapod_msgs EXPORT hexapodTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev)
install(DIRECTORY "${CMAKE_BINARY_DIR}/gen/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/hexapod_msgs_gen"
  COMPONENT dev FILES_MATCHING PATTERN "*.h" PATTERN ".fastddsgen" EXCLUDE)
