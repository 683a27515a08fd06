# C++ types from IDL with fastddsgen, at build time (generated code is never committed).
#
#   hexapod_idl_generate(<out_sources_var>
#     ROOT <dir holding pkg/msg/X.idl>
#     OUTPUT_DIR <dir that receives pkg/msg/X.h ...>
#     FILES pkg/msg/X.idl ...)
#
# One custom command per IDL file, so make/ninja run them in parallel (fastddsgen is a JVM start,
# about 2 s per call). Each call runs in a scratch directory of its own and only that file's four
# outputs are kept: fastddsgen writes every output flat into -d and also regenerates each type the
# file includes, which would give duplicate symbols (PLATFORM.md). The outputs land in
# <OUTPUT_DIR>/pkg/msg/, where the generated #include "pkg/msg/Y.h" lines expect them.
#
# Each command DEPENDS on its IDL file and, transitively, on every IDL file it includes, so editing
# a type regenerates it and its users. The includes are scanned at configure time, and every IDL
# file is a configure dependency, so adding an #include re-runs the scan.

find_program(HEXAPOD_FASTDDSGEN fastddsgen REQUIRED)

# Transitive #include "..." closure of one IDL file, as absolute paths under root.
function(_hexapod_idl_includes root rel out_var)
  set(pending "${rel}")
  set(seen "")
  while(pending)
    list(POP_FRONT pending current)
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${current}")
    if(NOT EXISTS "${root}/${current}")
      message(FATAL_ERROR "IDL file ${root}/${current} not found (included from ${rel})")
    endif()
    file(STRINGS "${root}/${current}" include_lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach(line IN LISTS include_lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" included "${line}")
      list(APPEND pending "${included}")
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen "${rel}")
  list(TRANSFORM seen PREPEND "${root}/")
  set(${out_var} "${seen}" PARENT_SCOPE)
endfunction()

# fastddsgen 2.3.0 rejects a member named like a type of its own module, case aside
# (geometry_msgs TransformStamped's "Transform transform": "already defined"), a struct named like
# a keyword (std_msgs' String), both of which rosidl accepts, and a type included twice. Such a member is written as an escaped identifier ("_transform": the same name in
# IDL, and fastddsgen's C++ accessor stays transform()) in a copy of the tree that only fastddsgen
# reads; rosidl_parser, which refuses escaped identifiers, keeps reading idl/ itself.
function(_hexapod_idl_fastddsgen_tree root out_root)
  file(GLOB_RECURSE idls RELATIVE "${root}" "${root}/*.idl")
  foreach(rel IN LISTS idls)
    file(READ "${root}/${rel}" text)
    string(REPLACE ";" "@SEMICOLON@" patched "${text}")  # a ';' would split CMake lists
    if(rel MATCHES "^([A-Za-z0-9_]+)/msg/")
      set(pkg "${CMAKE_MATCH_1}")
      string(REGEX MATCHALL " ${pkg}::msg::[A-Za-z0-9_]+ [a-z0-9_]+@SEMICOLON@" members "${patched}")
      foreach(member IN LISTS members)
        string(REGEX MATCH "::msg::([A-Za-z0-9_]+) ([a-z0-9_]+)@" _ "${member}")
        set(name "${CMAKE_MATCH_2}")
        string(TOLOWER "${CMAKE_MATCH_1}" type_lower)
        if(type_lower STREQUAL name)
          string(REPLACE " ${name}@" " _${name}@" escaped "${member}")
          string(REPLACE "${member}" "${escaped}" patched "${patched}")
        endif()
      endforeach()
    endif()
    # std_msgs' "struct String": an IDL keyword, case aside; fastddsgen wants it escaped too.
    string(REPLACE "struct String {" "struct _String {" patched "${patched}")
    string(REPLACE "@SEMICOLON@" ";" patched "${patched}")
    # rosidl's IDL has no include guards, and fastddsgen's preprocessor would define a type twice
    # where includes meet (Marker includes Point and Pose, Pose includes Point).
    string(MAKE_C_IDENTIFIER "HEXAPOD_IDL_${rel}" guard)
    string(TOUPPER "${guard}" guard)
    set(patched "#ifndef ${guard}\n#define ${guard}\n${patched}\n#endif  // ${guard}\n")
    set(current "")
    if(EXISTS "${out_root}/${rel}")
      file(READ "${out_root}/${rel}" current)
    endif()
    if(NOT current STREQUAL patched)  # rewrite only on change: its time stamp drives the rebuild
      file(WRITE "${out_root}/${rel}" "${patched}")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${root}/${rel}")
  endforeach()
endfunction()

function(hexapod_idl_generate out_sources_var)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "ROOT;OUTPUT_DIR" "FILES")
  if(NOT arg_ROOT OR NOT arg_OUTPUT_DIR OR NOT arg_FILES)
    message(FATAL_ERROR "hexapod_idl_generate: ROOT, OUTPUT_DIR and FILES are required")
  endif()
  set(source_root "${arg_ROOT}")
  set(arg_ROOT "${arg_OUTPUT_DIR}/.idl")
  _hexapod_idl_fastddsgen_tree("${source_root}" "${arg_ROOT}")
  set(sources "")
  foreach(rel IN LISTS arg_FILES)
    if(NOT rel MATCHES "^([A-Za-z0-9_]+)/msg/([A-Za-z0-9_]+)\\.idl$")
      message(FATAL_ERROR "hexapod_idl_generate: '${rel}' is not of the form pkg/msg/Type.idl")
    endif()
    set(pkg "${CMAKE_MATCH_1}")
    set(type "${CMAKE_MATCH_2}")
    set(idl "${arg_ROOT}/${rel}")
    set(out "${arg_OUTPUT_DIR}/${pkg}/msg")
    set(scratch "${arg_OUTPUT_DIR}/.fastddsgen/${pkg}_${type}")
    set(own_outputs "${type}.h" "${type}.cxx" "${type}PubSubTypes.h" "${type}PubSubTypes.cxx")
    set(outputs "${own_outputs}")
    list(TRANSFORM outputs PREPEND "${out}/")

    _hexapod_idl_includes("${arg_ROOT}" "${rel}" included_idls)

    set(copies "")
    foreach(file IN LISTS own_outputs)
      # Plain copy, not copy_if_different: the outputs must be newer than the IDL afterwards.
      list(APPEND copies COMMAND "${CMAKE_COMMAND}" -E copy "${scratch}/${file}" "${out}/${file}")
    endforeach()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND "${CMAKE_COMMAND}" -E rm -rf "${scratch}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${scratch}/tmp" "${out}"
      COMMAND "${HEXAPOD_FASTDDSGEN}" -typeros2 -replace -I "${arg_ROOT}" -t "${scratch}/tmp"
              -d "${scratch}" "${idl}"
      ${copies}
      DEPENDS "${idl}" ${included_idls}
      COMMENT "fastddsgen ${rel}"
      VERBATIM)
    list(APPEND sources "${out}/${type}.cxx" "${out}/${type}PubSubTypes.cxx")
  endforeach()
  set(${out_sources_var} "${sources}" PARENT_SCOPE)
endfunction()
