# The dependency direction is enforced by the build (cmake/HexapodTargets.cmake): a target that
# includes a header of a library it does not link does not compile. Two probe targets outside
# `all`, each linking hexapod_core: one includes a core header (must build), one a simulator
# header (must fail, on that include).
foreach(probe includes_core includes_sim)
  add_library(layering_${probe} OBJECT EXCLUDE_FROM_ALL ${probe}.cpp)
  target_link_libraries(layering_${probe} PRIVATE hexapod_core)
  add_test(NAME layering_core_${probe}
    COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}" --target layering_${probe})
endforeach()
set_tests_properties(layering_core_includes_core PROPERTIES LABELS "unit;layering" RESOURCE_LOCK build_tree)
set_tests_properties(layering_core_includes_sim PROPERTIES LABELS "unit;layering" RESOURCE_LOCK build_tree
  PASS_REGULAR_EXPRESSION "hexapod/sim/world.hpp: No such file or directory")

# The direction itself: a library linking one of a folder added after its own stops the configure.
add_test(NAME layering_a_dependency_up_the_stack_stops_the_configure
  COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/direction" -B "${CMAKE_CURRENT_BINARY_DIR}/direction"
          -DHEXAPOD_ROOT=${PROJECT_SOURCE_DIR})
set_tests_properties(layering_a_dependency_up_the_stack_stops_the_configure PROPERTIES LABELS "unit;layering"
  PASS_REGULAR_EXPRESSION "hexapod_low \\(src/low\\) links hexapod_high, which is not defined yet")

# The allow-list: an edge in the right order that the layer table lacks stops the configure too.
add_test(NAME layering_an_edge_the_table_lacks_stops_the_configure
  COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/allowlist" -B "${CMAKE_CURRENT_BINARY_DIR}/allowlist"
          -DHEXAPOD_ROOT=${PROJECT_SOURCE_DIR})
set_tests_properties(layering_an_edge_the_table_lacks_stops_the_configure PROPERTIES LABELS "unit;layering"
  PASS_REGULAR_EXPRESSION "hexapod_high \\(src/high\\) links hexapod_low \\(src/low\\), which the layer")

# README.md's architecture table says what cmake/HexapodLayers.cmake enforces, folder by folder.
add_test(NAME layering_the_readmes_table_is_the_enforced_one
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_readme_table.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(layering_the_readmes_table_is_the_enforced_one PROPERTIES LABELS "unit;layering")
