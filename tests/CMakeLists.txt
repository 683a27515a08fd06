# One test executable per area; system tests start real processes.
include(GoogleTest)
set(areas layering install mcap record core fuzzy hw supervisor servo idl dds service dynamixel sim system experiment interop reliability ros2 bench)
if(HEXAPOD_UNIT_TESTS_ONLY)
  set(areas core fuzzy hw supervisor servo)  # no processes, devices or DDS: quick, and safe inside an image build
endif()
add_subdirectory(support)
foreach(area IN LISTS areas)
  add_subdirectory(${area})
endforeach()
