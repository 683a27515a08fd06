"""RViz 2 on one hexapod-dds robot: ros2 launch hexapod_viz view.launch.py [namespace:=hexapod]

Nothing else is needed on the ROS 2 machine: the robot publishes its own description
(/NS/robot_description), TF (/tf, /tf_static, frames NS/...) and stability markers, so no
robot_state_publisher runs here. rviz/hexapod.rviz names namespace "hexapod"; for another one
this writes a copy with the names replaced into a temporary file and starts rviz2 with that.

Not run in this project's CI (Debian 12 has no rviz2 and no launch): tests/ros2/check_viz.py
compiles this file and tests config_for_namespace(). The launch imports sit inside the functions
so that it can import this file without ROS 2.
"""
import os
import re
import tempfile

DEFAULT_NAMESPACE = 'hexapod'


def config_for_namespace(text, namespace):
    """The RViz config text with the topics, frames and TF prefix of `namespace`."""
    if not re.fullmatch(r'[A-Za-z_][A-Za-z0-9_]*', namespace):
        raise ValueError(f'namespace {namespace!r}: one ROS name token expected, e.g. r2')
    # "hexapod" as a whole name segment: "/hexapod/x", "hexapod/G", "TF Prefix: hexapod".
    return re.sub(r'(?<=[ /])' + DEFAULT_NAMESPACE + r'(?=/|$)', namespace, text, flags=re.MULTILINE)


def _rviz(context):
    from ament_index_python.packages import get_package_share_directory
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    namespace = LaunchConfiguration('namespace').perform(context)
    config = os.path.join(get_package_share_directory('hexapod_viz'), 'rviz', 'hexapod.rviz')
    if namespace != DEFAULT_NAMESPACE:
        with open(config, encoding='utf-8') as f:
            text = config_for_namespace(f.read(), namespace)
        fd, config = tempfile.mkstemp(prefix=f'hexapod_viz_{namespace}_', suffix='.rviz')
        with os.fdopen(fd, 'w', encoding='utf-8') as f:
            f.write(text)
    # One node name per robot, so that two views on one domain do not share a name.
    return [Node(package='rviz2', executable='rviz2', name=f'rviz_{namespace}',
                 arguments=['-d', config], output='screen')]


def generate_launch_description():
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument, OpaqueFunction

    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value=DEFAULT_NAMESPACE,
                              description="The robot's --namespace: topics /NS/..., frames NS/..."),
        OpaqueFunction(function=_rviz),
    ])
