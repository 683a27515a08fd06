# One test executable per area; system tests start real processes.
include(GoogleTest)
foreach(area core fuzzy hw idl dds dynamixel sim system experiment interop reliability)
  add_subdirectory(${area})
endforeach()
