# What every test shares: child processes and domain leases, the allocation counter, the robot
# description, and where the source tree's data files are (the tests load those, not installed ones).
add_library(hexapod_test_support STATIC alloc_counter.cpp)
target_include_directories(hexapod_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(hexapod_test_support PUBLIC hexapod_proc hexapod_core PRIVATE hexapod_warnings)
target_compile_definitions(hexapod_test_support PUBLIC
  HEXAPOD_CONFIG_DIR="${HEXAPOD_CONFIG_DIR}"
  HEXAPOD_QOS_DIR="${HEXAPOD_QOS_DIR}"
  HEXAPOD_DEFAULT_QOS_FILE="${HEXAPOD_QOS_DIR}/hexapod_qos.xml"
  HEXAPOD_DEFAULT_ROBOT_FILE="${HEXAPOD_CONFIG_DIR}/robot.yaml"
  HEXAPOD_DEFAULT_FUZZY_FILE="${HEXAPOD_CONFIG_DIR}/fuzzy_pd.fll")
