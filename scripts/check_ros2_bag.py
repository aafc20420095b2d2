#!/usr/bin/env python3
"""Reads a run's trajectory_ros2.mcap with two standard ROS 2 bag readers and checks it against
the run's trajectory.csv.

    trajopt solve problems/fr3v2_pick_place.toml --ros2 -o out/ref
    /work/venv/bin/python scripts/check_ros2_bag.py out/ref

Needs `rosbags` (tested with 0.11.9) and `mcap` + `mcap-ros2-support` (1.6.0 / 0.6.0):
`pip install rosbags mcap mcap-ros2-support`.

1. rosbags: `rosbags.rosbag2.Reader` opens the file (it refuses an MCAP whose profile is not
   `ros2`); the message types are built from the definitions embedded in the bag
   (`get_types_from_msg`, not a stock typestore), and every message is deserialised with them.
2. mcap-ros2-support: its `DecoderFactory` parses the same embedded `ros2msg` definitions on its
   own and decodes every CDR message.

Checked: the topics and types; `/joint_trajectory` is one JointTrajectory whose joint names are
trajectory.csv's joint columns and whose points equal its rows — positions, velocities, efforts
to 1e-12, time_from_start to the nanosecond it is rounded to; `accelerations` equal
trajectory.json's; one JointState and one TFMessage per row; composing `/tf` from `world` gives
the ee_* columns to 1e-12. Exits 1 on the first mismatch, 0 with a summary otherwise.
"""

import csv
import json
import sys
from pathlib import Path

import numpy as np
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

TOL = 1e-12


def fail(message):
    print(f'FAIL: {message}')
    sys.exit(1)


def read_csv(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return header, data


def quat_matrix(x, y, z, w):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def compose_ee(transforms, parent_of, pose_of):
    world = {'world': (np.eye(3), np.zeros(3))}
    for t in transforms:
        parent = parent_of(t)
        if parent not in world:
            fail(f'/tf: frame {parent!r} used before it is defined')
        rp, pp = world[parent]
        r, p = pose_of(t)
        world[child_of(t)] = (rp @ r, pp + rp @ p)
    return world['ee'][1]


def child_of(t):
    return t.child_frame_id


def check_trajectory(msg, header, data, json_points, reader_name):
    joints = [h[2:] for h in header if h.startswith('q_')]
    if list(msg.joint_names) != joints:
        fail(f'{reader_name}: joint_names {msg.joint_names} != {joints}')
    if len(msg.points) != len(data):
        fail(f'{reader_name}: {len(msg.points)} points, {len(data)} rows')
    col = {h: i for i, h in enumerate(header)}
    worst = 0.0
    worst_time = 0.0
    for k, (p, row) in enumerate(zip(msg.points, data)):
        for field, prefix in (('positions', 'q_'), ('velocities', 'qd_'), ('effort', 'tau_')):
            got = np.asarray(getattr(p, field))
            want = np.array([row[col[prefix + j]] for j in joints])
            err = np.max(np.abs(got - want)) if len(want) else 0.0
            worst = max(worst, err)
            if not err <= TOL:
                fail(f'{reader_name}: point {k} {field} differs by {err}')
        acc = np.asarray(p.accelerations)
        if json_points is not None:
            err = np.max(np.abs(acc - np.array(json_points[k]['accelerations'])))
            if not err <= TOL:
                fail(f'{reader_name}: point {k} accelerations differ from trajectory.json by {err}')
        t = p.time_from_start.sec + p.time_from_start.nanosec * 1e-9
        worst_time = max(worst_time, abs(t - row[col['time']]))
        if abs(t - row[col['time']]) > 0.5e-9 + TOL:
            fail(f'{reader_name}: point {k} time_from_start {t} vs {row[col["time"]]}')
    return worst, worst_time


def with_rosbags(bag, header, data, json_points):
    col = {h: i for i, h in enumerate(header)}
    ts = get_typestore(Stores.EMPTY)
    counts = {}
    with Reader(bag) as reader:
        for c in reader.connections:
            # The concatenated definitions, dependencies and all, as rosbags' AnyReader reads them.
            ts.register(get_types_from_msg(c.msgdef.data, c.msgtype))
        result = None
        for connection, _, raw in reader.messages():
            msg = ts.deserialize_cdr(raw, connection.msgtype)
            counts[connection.topic] = counts.get(connection.topic, 0) + 1
            if connection.topic == '/joint_trajectory':
                result = check_trajectory(msg, header, data, json_points, 'rosbags')
            elif connection.topic == '/tf':
                row = data[counts['/tf'] - 1]
                ee = compose_ee(
                    msg.transforms,
                    lambda t: t.header.frame_id,
                    lambda t: (quat_matrix(t.transform.rotation.x, t.transform.rotation.y,
                                           t.transform.rotation.z, t.transform.rotation.w),
                               np.array([t.transform.translation.x, t.transform.translation.y,
                                         t.transform.translation.z])),
                )
                want = np.array([row[col['ee_x']], row[col['ee_y']], row[col['ee_z']]])
                if not np.max(np.abs(ee - want)) <= TOL:
                    fail(f'rosbags: /tf sample {counts["/tf"]} ee off by {np.abs(ee - want).max()}')
            elif connection.topic == '/joint_states':
                row = data[counts['/joint_states'] - 1]
                want = [row[col['q_' + n]] for n in msg.name]
                if not np.max(np.abs(np.asarray(msg.position) - want)) <= TOL:
                    fail(f'rosbags: /joint_states sample {counts["/joint_states"]} differs')
        types = {c.topic: c.msgtype for c in reader.connections}
    return counts, types, result


def with_mcap_ros2(bag, header, data, json_points):
    counts = {}
    result = None
    with open(bag, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        profile = reader.get_header().profile
        for schema, channel, message, msg in reader.iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == '/joint_trajectory':
                result = check_trajectory(msg, header, data, json_points, 'mcap-ros2-support')
    return profile, counts, result


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    run = Path(sys.argv[1])
    bag = run / 'trajectory_ros2.mcap'
    header, data = read_csv(run / 'trajectory.csv')
    json_path = run / 'trajectory.json'
    json_points = json.loads(json_path.read_text())['points'] if json_path.exists() else None

    counts, types, (worst, worst_time) = with_rosbags(bag, header, data, json_points)
    expected = {
        '/joint_trajectory': 'trajectory_msgs/msg/JointTrajectory',
        '/joint_states': 'sensor_msgs/msg/JointState',
        '/tf': 'tf2_msgs/msg/TFMessage',
    }
    if types != expected:
        fail(f'topics {types}')
    n = len(data)
    if counts != {'/joint_trajectory': 1, '/joint_states': n, '/tf': n}:
        fail(f'message counts {counts} for {n} rows')
    print(f'rosbags: {sum(counts.values())} messages on {len(types)} topics read; '
          f'JointTrajectory = trajectory.csv: {n} points, worst |Δ| {worst:.1e} '
          f'(positions, velocities, efforts), time_from_start within {worst_time:.1e} s; '
          f'/tf composes to ee_* within {TOL:.0e}')

    profile, counts2, (worst2, _) = with_mcap_ros2(bag, header, data, json_points)
    if profile != 'ros2' or counts2 != counts:
        fail(f'mcap-ros2-support: profile {profile!r}, counts {counts2}')
    print(f'mcap-ros2-support: profile {profile!r}, {sum(counts2.values())} messages decoded '
          f'from the embedded definitions; JointTrajectory worst |Δ| {worst2:.1e}')
    print('OK')


if __name__ == '__main__':
    main()
