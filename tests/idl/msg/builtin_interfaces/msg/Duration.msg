# Fields as in ROS 2 rcl_interfaces (rolling); comments abridged.
# Seconds component, range is valid over any possible int32 value.
int32 sec

# Nanoseconds component in the range of [0, 1e9).
uint32 nanosec
