# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# Used to send raw mesh files.
string filename
uint8[] data
