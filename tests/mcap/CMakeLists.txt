# MCAP writer and reader. Not `unit`: the kill-safety test forks a recorder and SIGKILLs it.
add_executable(hexapod_mcap_tests test_mcap.cpp)
target_link_libraries(hexapod_mcap_tests PRIVATE hexapod_mcap GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(hexapod_mcap_tests PROPERTIES LABELS mcap TIMEOUT 120)

# A file of ours read by the MCAP project's own TypeScript reader (@mcap/core), every message
# decoded with its ros2msg schema (@foxglove/rosmsg2-serialization). The packages are pinned by
# js/package-lock.json and installed with `npm ci` into the build tree when the test runs: no
# npm, or no registry, is a failure of this test, not a skip.
add_executable(mcap_write_sample mcap_write_sample.cpp)
target_link_libraries(mcap_write_sample PRIVATE hexapod_mcap hexapod_warnings)
set(mcap_js_dir "${CMAKE_CURRENT_BINARY_DIR}/js")
foreach(file package.json package-lock.json install.mjs check_mcap.mjs)
  configure_file(js/${file} "${mcap_js_dir}/${file}" COPYONLY)
endforeach()
# No `;` in the sh script: CMake would split the argument there.
set(mcap_run_node "command -v node >/dev/null 2>&1 && exec node \"$@\" || \
echo 'FAIL: node is not installed (Debian: apt-get install nodejs npm)' && exit 1")
add_test(NAME mcap_read_by_mcap_core
  COMMAND sh -c "${mcap_run_node}" sh "${mcap_js_dir}/check_mcap.mjs" "${mcap_js_dir}"
          "$<TARGET_FILE:mcap_write_sample>" "${CMAKE_CURRENT_BINARY_DIR}/sample")
set_tests_properties(mcap_read_by_mcap_core PROPERTIES LABELS interop TIMEOUT 300)
