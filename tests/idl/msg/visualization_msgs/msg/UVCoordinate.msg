# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# Location of the pixel as a ratio of the width of a 2D texture, in [0.0-1.0].
float32 u
float32 v
