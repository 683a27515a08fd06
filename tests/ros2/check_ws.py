#!/usr/bin/env python3
"""Checks of scripts/ros2-colcon-build.sh on its colcon workspace. Exit 0 when all held, 1 with
the first failed check.

  check_ws.py msgs < print_msgs output   the values hexapod_msgs_check/main.cpp set, read back
  check_ws.py viz SHARE_DIR              hexapod_viz's installed RViz config and launch file
"""
import importlib.util
import math
import sys

import yaml

sys.dont_write_bytecode = True  # importing the launch file must not leave __pycache__ behind


def check(ok, what):
    if not ok:
        sys.exit(f'check_ws: FAIL: {what}')


def check_msgs(text):
    docs = list(yaml.safe_load_all(text))
    check(len(docs) == 3, f'3 YAML documents from print_msgs, got {len(docs)}')
    for name in ('hexapod_msgs/msg/GaitCommand', 'hexapod_msgs/msg/StabilityState'):
        check(f'--- # {name}\n' in text, f'rosidl_generator_traits::name() printed {name}')
    cmd, st, c = docs
    close = math.isclose
    check(cmd['header']['stamp'] == {'sec': 12, 'nanosec': 500000000}
          and cmd['header']['frame_id'] == 'base_link', f'GaitCommand header: {cmd["header"]}')
    check(cmd['command'] == 1 and cmd['controller'] == 3 and cmd['command_id'] == 7,
          'GaitCommand command WALK (1), controller FUZZY_PD (3), command_id 7')
    check(close(cmd['step_length'], 0.04) and close(cmd['step_height'], 0.03)
          and close(cmd['period'], 1.6) and close(cmd['lease_duration'], 5.0),
          'GaitCommand step_length 0.04 m, step_height 0.03 m, period 1.6 s, lease 5 s')
    points = st['support_polygon']['points']
    check(st['header']['frame_id'] == 'G' and close(st['cog']['z'], 0.14)
          and [(p['x'], p['y']) for p in points] == [(0.2, 0.1), (-0.2, 0.1), (0.0, -0.15)],
          'StabilityState frame G, cog z 0.14 m, support polygon of 3 points')
    check(close(st['stability_margin'], 0.031) and st['supporting_set'] == 1
          and st['statically_stable'] is True and st['e_x'] == 0,
          'StabilityState margin 0.031 m, SET_A (1), stable, e_x default 0')
    check(c == {'command': 2, 'command_id': 8, 'frame_id': 'base_link'},
          f'C GaitCommand STOP (2), command_id 8, frame_id base_link: {c}')
    print('check_ws: hexapod_msgs C++ and C types hold and print what was set')


def rviz_names(cfg):
    """Fixed frame and, per display class, its topic / TF prefix / QoS as the robot needs them."""
    vm = cfg['Visualization Manager']
    displays = {d['Class']: d for d in vm['Displays']}
    for cls in ('Grid', 'RobotModel', 'TF', 'MarkerArray'):
        check(f'rviz_default_plugins/{cls}' in displays, f'a rviz_default_plugins/{cls} display')
    model = displays['rviz_default_plugins/RobotModel']
    topic = model['Description Topic']
    check(model['Description Source'] == 'Topic', 'RobotModel Description Source: Topic')
    check(topic['Durability Policy'] == 'Transient Local' and topic['Reliability Policy'] == 'Reliable',
          'RobotModel description topic reliable + transient local, as the robot writes it')
    return (vm['Global Options']['Fixed Frame'], topic['Value'], model['TF Prefix'],
            displays['rviz_default_plugins/MarkerArray']['Topic']['Value'])


def check_viz(share):
    rviz = f'{share}/rviz/hexapod.rviz'
    launch = f'{share}/launch/view.launch.py'
    with open(rviz, encoding='utf-8') as f:
        text = f.read()
    cfg = yaml.safe_load(text)
    check(isinstance(cfg, dict) and 'Panels' in cfg, f'{rviz}: an RViz config (Panels, ...)')
    want = ('hexapod/G', '/hexapod/robot_description', 'hexapod', '/hexapod/stability_markers')
    got = rviz_names(cfg)
    check(got == want, f'{rviz}: fixed frame, description topic, TF prefix, markers {got}, want {want}')

    spec = importlib.util.spec_from_file_location('view_launch', launch)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # compiles it; the launch imports are inside its functions
    check(callable(getattr(module, 'generate_launch_description', None)),
          f'{launch}: defines generate_launch_description()')
    r2 = module.config_for_namespace(text, 'r2')
    got = rviz_names(yaml.safe_load(r2))
    want = ('r2/G', '/r2/robot_description', 'r2', '/r2/stability_markers')
    check(got == want, f'namespace r2: {got}, want {want}')
    check('hexapod' not in yaml.safe_dump(yaml.safe_load(r2)), 'namespace r2: no "hexapod" left')
    print(f'check_ws: RViz config names hexapod/G, /hexapod/robot_description, TF prefix hexapod,'
          ' /hexapod/stability_markers (and r2 for namespace r2); the launch file compiles')


if __name__ == '__main__':
    if sys.argv[1:2] == ['msgs']:
        check_msgs(sys.stdin.read())
    elif sys.argv[1:2] == ['viz'] and len(sys.argv) == 3:
        check_viz(sys.argv[2])
    else:
        sys.exit(__doc__)
