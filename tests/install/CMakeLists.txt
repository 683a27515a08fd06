# cmake --install gives an exported hexapod:: package a separate project builds and links against,
# and installed programs find their data files in the prefix.
add_test(NAME install_consumer_builds_against_the_installed_tree
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run.sh" "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/work")
# The consumer's robot and QoS files are the installed ones: <prefix>/share/hexapod_dds/...
set_tests_properties(install_consumer_builds_against_the_installed_tree PROPERTIES LABELS install TIMEOUT 300
  RESOURCE_LOCK build_tree
  PASS_REGULAR_EXPRESSION "robot [^\n]*/work/prefix/share/hexapod_dds/config/robot.yaml\nqos [^\n]*/work/prefix/share/hexapod_dds/qos/hexapod_qos.xml\njoints 18"
  FAIL_REGULAR_EXPRESSION "install consumer:|hexapod_consumer:")
