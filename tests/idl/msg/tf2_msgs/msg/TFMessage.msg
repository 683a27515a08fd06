# Fields as in ROS 2 geometry2 (rolling).
geometry_msgs/TransformStamped[] transforms
