# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
# The transform from header.frame_id to child_frame_id at header.stamp (tf2).
std_msgs/Header header
string child_frame_id
Transform transform
