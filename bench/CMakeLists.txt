foreach(area core fuzzy dds sim dynamixel safety)
  add_subdirectory(${area})
endforeach()
