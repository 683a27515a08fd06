# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
float32 r
float32 g
float32 b
float32 a
