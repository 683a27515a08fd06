# Fields as in ROS 2 common_interfaces (rolling); comments abridged.
Marker[] markers
