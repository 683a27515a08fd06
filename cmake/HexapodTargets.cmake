# One target per folder: src/<area>/ holds its sources and private headers, include/hexapod/<area>/
# its public headers.
#
#   hexapod_library(<name> AREA <area> SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
#
# The dependency direction is enforced by the compiler, not by review: each library's headers are
# reachable only through an include root of its own in the build tree
# (<build>/include-roots/<area>/hexapod/<area> -> include/hexapod/<area>), and that root is a
# usage requirement of the library. A source that includes hexapod/<x>/... without linking the
# library of <x> (directly, or through a PUBLIC dependency) fails with "No such file or directory".
# tests/layering checks that this holds.
#
# And the direction: the top-level CMakeLists.txt adds the folders in dependency order, and a
# library may link only project libraries of folders added before its own, so a dependency that
# points up the stack (core linking service, say) stops the configure with the pair named.
# Within that order, each folder may link only the folders its entry in HexapodLayers.cmake
# names (the README's table): an edge the table lacks stops the configure too.

include("${CMAKE_CURRENT_LIST_DIR}/HexapodLayers.cmake")

# Stops the configure if target `name` of folder `area` links a project library that the layer
# table does not allow it (deps: what it links; non-project names are skipped).
function(hexapod_check_layers name area)
  if(NOT DEFINED HEXAPOD_LAYER_${area})
    message(FATAL_ERROR "${name} (src/${area}): src/${area} has no entry in the layer table (cmake/HexapodLayers.cmake)")
  endif()
  foreach(dep IN LISTS ARGN)
    if(NOT dep MATCHES "^hexapod_" OR dep STREQUAL "hexapod_warnings" OR NOT TARGET ${dep})
      continue()
    endif()
    get_target_property(dep_area ${dep} HEXAPOD_AREA)
    if(NOT dep_area)
      message(FATAL_ERROR "${name} (src/${area}) links ${dep}, which belongs to no folder of the layer table")
    endif()
    if(NOT dep_area STREQUAL area AND NOT dep_area IN_LIST HEXAPOD_LAYER_${area})
      set(allowed "${HEXAPOD_LAYER_${area}}")
      if(NOT allowed)
        set(allowed "no project folder")
      endif()
      message(FATAL_ERROR "${name} (src/${area}) links ${dep} (src/${dep_area}), which the layer table does not allow: "
        "src/${area} may depend on ${allowed} (cmake/HexapodLayers.cmake, README.md's architecture table)")
    endif()
  endforeach()
endfunction()

# The include root of one area's public headers, created at configure time.
function(hexapod_include_root area out_var)
  set(root "${PROJECT_BINARY_DIR}/include-roots/${area}")
  if(NOT EXISTS "${root}/hexapod/${area}")
    file(MAKE_DIRECTORY "${root}/hexapod")
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/include/hexapod/${area}" "${root}/hexapod/${area}" SYMBOLIC)
  endif()
  set(${out_var} "${root}" PARENT_SCOPE)
endfunction()

function(hexapod_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "AREA" "SOURCES;PUBLIC;PRIVATE")
  if(NOT arg_AREA OR NOT arg_SOURCES)
    message(FATAL_ERROR "hexapod_library(${name}): AREA and SOURCES are required")
  endif()
  foreach(dep IN LISTS arg_PUBLIC arg_PRIVATE)
    if(dep MATCHES "^hexapod_" AND NOT TARGET ${dep})
      message(FATAL_ERROR "${name} (src/${arg_AREA}) links ${dep}, which is not defined yet: a library may "
        "depend only on the folders before its own in the top-level CMakeLists.txt (dependency order)")
    endif()
  endforeach()
  hexapod_check_layers(${name} ${arg_AREA} ${arg_PUBLIC} ${arg_PRIVATE})
  add_library(${name} STATIC ${arg_SOURCES})
  add_library(hexapod::${arg_AREA} ALIAS ${name})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${arg_AREA} HEXAPOD_AREA ${arg_AREA})
  if(EXISTS "${PROJECT_SOURCE_DIR}/include/hexapod/${arg_AREA}")
    hexapod_include_root(${arg_AREA} root)
    target_include_directories(${name} PUBLIC
      "$<BUILD_INTERFACE:${root}>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/hexapod/${arg_AREA}"
      DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/hexapod" COMPONENT dev)
  endif()
  target_link_libraries(${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} $<BUILD_INTERFACE:hexapod_warnings>)
  install(TARGETS ${name} EXPORT hexapodTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev)
endfunction()

# An executable of the project, installed into bin/; its folder's layer-table entry applies.
function(hexapod_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  get_filename_component(area "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  hexapod_check_layers(${name} ${area} ${arg_LIBS})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} hexapod_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endfunction()
