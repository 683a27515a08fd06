# Interoperability: a Cyclone DDS client (the second vendor, in C) built from the same IDL.

# --- Cyclone DDS types: idl/ rewritten to ROS 2 wire names, then idlc ------------------------------
find_package(CycloneDDS REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

include("${PROJECT_SOURCE_DIR}/idl/idl_files.cmake")
set(wire_dir "${CMAKE_CURRENT_BINARY_DIR}/wire_idl")
file(MAKE_DIRECTORY "${wire_dir}")
set(wire_files "")
foreach(rel IN LISTS HEXAPOD_IDL_FILES)
  get_filename_component(rel_dir "${rel}" DIRECTORY)
  add_custom_command(
    OUTPUT "${wire_dir}/${rel}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${wire_dir}/${rel_dir}"
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/ros2_wire_idl.py"
            "${PROJECT_SOURCE_DIR}/idl/${rel}" "${wire_dir}/${rel}"
    DEPENDS "${PROJECT_SOURCE_DIR}/idl/${rel}" "${CMAKE_CURRENT_SOURCE_DIR}/ros2_wire_idl.py"
    COMMENT "ROS 2 wire names for Cyclone: ${rel}"
    VERBATIM)
  list(APPEND wire_files "${wire_dir}/${rel}")
endforeach()
# FINAL: what rosidl and fastddsgen assume for plain structs; idlc then writes XCDR1.
idlc_generate(TARGET hexapod_cyclone_types FILES ${wire_files} BASE_DIR "${wire_dir}" INCLUDES "${wire_dir}"
  DEFAULT_EXTENSIBILITY final)
# Generated code: compiled once, without hexapod_warnings.
add_library(hexapod_cyclone_msgs STATIC)
target_link_libraries(hexapod_cyclone_msgs PRIVATE hexapod_cyclone_types PUBLIC CycloneDDS::ddsc)
target_include_directories(hexapod_cyclone_msgs SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")

add_executable(hexapod_cyclone_client cyclone_client/main.c cyclone_client/checks.c)
target_link_libraries(hexapod_cyclone_client PRIVATE hexapod_cyclone_msgs m hexapod_warnings)
set_target_properties(hexapod_cyclone_client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

# What RViz / Foxglove get from hexapod_state_publisher, read by the second vendor.
add_executable(hexapod_cyclone_viz cyclone_client/viz_main.c cyclone_client/checks.c)
target_link_libraries(hexapod_cyclone_viz PRIVATE hexapod_cyclone_msgs m hexapod_warnings)
set_target_properties(hexapod_cyclone_viz PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
