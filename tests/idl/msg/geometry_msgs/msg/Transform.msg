# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# The transform between two coordinate frames in free space.
Vector3 translation
Quaternion rotation
