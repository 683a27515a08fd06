# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# A pose in free space: position and orientation.
Point position
Quaternion orientation
