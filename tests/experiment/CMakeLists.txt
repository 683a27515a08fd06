# hexapod_experiment: the summary maths on synthetic rows, the command line, and one tiny grid run
# end to end (real gateway, control and plot processes).
add_executable(test_experiment test_summary.cpp test_experiment_cli.cpp test_study.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(test_experiment PRIVATE hexapod_experiment_lib hexapod_mcap nlohmann_json::nlohmann_json hexapod_core hexapod_sim hexapod_hw hexapod_fuzzy GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_experiment PRIVATE
  HEXAPOD_EXPERIMENT_EXE="$<TARGET_FILE:hexapod_experiment>")
add_dependencies(test_experiment hexapod_experiment hexapod_gateway hexapod_control hexapod_record)
gtest_discover_tests(test_experiment DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 150 LABELS experiment)

# The README's headline through the real processes on ten randomised worlds: 20 lockstep runs of
# 30 s simulated (about 40 s idle, 56 s beside a 2-job study), so a budget of its own.
add_executable(test_headline test_headline.cpp)
target_link_libraries(test_headline PRIVATE GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_headline PRIVATE HEXAPOD_EXPERIMENT_EXE="$<TARGET_FILE:hexapod_experiment>")
add_dependencies(test_headline hexapod_experiment hexapod_gateway hexapod_control)
gtest_discover_tests(test_headline DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 400 LABELS experiment)

# The claims report (scripts/claims_report.py): its statistics, and docs/experiments/claims/claims.md
# regenerated from the committed runs.csv (a hand-edited or stale figure fails).
add_test(NAME ClaimsReport COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_claims_report.py")
set_tests_properties(ClaimsReport PROPERTIES LABELS "experiment;unit" TIMEOUT 300)

# Every result table in the docs from data: each committed report regenerated from its CSVs, and
# the tables embedded in README.md and docs/experiments.md equal to those reports.
add_test(NAME DocsFromData COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_docs_from_data.py")
set_tests_properties(DocsFromData PROPERTIES LABELS "experiment;unit" TIMEOUT 600)
