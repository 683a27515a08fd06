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
