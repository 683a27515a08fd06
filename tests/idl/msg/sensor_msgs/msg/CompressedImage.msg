# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# A compressed image.
std_msgs/Header header
string format
uint8[] data
