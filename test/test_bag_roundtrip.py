"""rosbag2 out and in: exact round trips, labels as ground truth, clear errors for bad bags."""
import json
import shutil
import subprocess
import sys

from fhmm_ros.mocap import BagError, load_bag, load_dataset, load_robot, Motion, read_takes
from fhmm_ros.mocap.bag import (IF_PRESENT, joint_state_bytes, JOINT_TOPIC, JOINT_TYPE,
                                LABEL_TOPIC, typestore, write_bag)
from fhmm_ros.tools import mocap2bag
import numpy as np
import pytest
from rosbags.rosbag2 import Reader, Writer
import tiny_mocap

FIXTURES = tiny_mocap.directory()
NAMES = load_robot().joint_names


def synthetic(label, frames, seed, rate=30.0):
    """Make up a smooth motion of the humanoid."""
    t = np.arange(frames)[:, None] / rate
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, size=20)
    return Motion(joint_names=NAMES, positions=0.8 * np.sin(2.0 * t + phase), rate=rate,
                  label=label, source=f'synthetic-{seed}')


MOTIONS = [synthetic('wave', 40, 1), synthetic('bow', 25, 2), synthetic('wave', 31, 3)]


def raw_bag(path, messages, topic=JOINT_TOPIC, msgtype=JOINT_TYPE):
    """Write (ns, cdr bytes) messages on one topic with rosbags directly."""
    with Writer(path, version=9) as writer:
        conn = writer.add_connection(topic, msgtype, typestore=typestore())
        for ns, data in messages:
            writer.write(conn, ns, data)
    return path


@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_motions_come_back_exactly_with_their_labels(tmp_path, storage):
    write_bag(MOTIONS, tmp_path / 'bag', storage=storage)
    back = load_bag(tmp_path / 'bag', rate=30.0)
    assert [m.label for m in back] == ['wave', 'bow', 'wave']
    for original, loaded in zip(MOTIONS, back):
        assert loaded.joint_names == NAMES and loaded.rate == 30.0
        np.testing.assert_array_equal(loaded.positions, original.positions)


def test_a_motion_whose_positions_are_column_major_is_written_as_well(tmp_path):
    m = MOTIONS[0]
    column_major = Motion(m.joint_names, np.asfortranarray(m.positions), m.rate, m.label,
                          m.source)
    write_bag([column_major], tmp_path / 'bag')
    back, = load_bag(tmp_path / 'bag')
    np.testing.assert_allclose(back.positions, m.positions, atol=1e-12)


def test_label_topic_and_metadata_tell_the_take_of_every_frame(tmp_path):
    records = write_bag(MOTIONS, tmp_path / 'bag')
    assert read_takes(tmp_path / 'bag') == records
    assert [r['frames'] for r in records] == [40, 25, 31]
    assert all(r['end_ns'] < n['start_ns'] for r, n in zip(records, records[1:]))
    ts = typestore()
    with Reader(tmp_path / 'bag') as reader:
        labels = [(ns, ts.deserialize_cdr(raw, c.msgtype).data)
                  for c, ns, raw in reader.messages() if c.topic == LABEL_TOPIC]
        stamps = [ns for c, ns, _ in reader.messages() if c.topic == JOINT_TOPIC]
    assert labels == [(r['start_ns'], r['label']) for r in records]
    assert len(stamps) == 96 and stamps[0] == records[0]['start_ns']
    assert np.diff(stamps) == pytest.approx(1e9 / 30, abs=1)


def test_joint_states_carry_stamps_and_finite_difference_velocities(tmp_path):
    write_bag(MOTIONS[:1], tmp_path / 'bag')
    ts = typestore()
    with Reader(tmp_path / 'bag') as reader:
        msgs = [(ns, ts.deserialize_cdr(raw, c.msgtype)) for c, ns, raw in reader.messages()
                if c.topic == JOINT_TOPIC]
    ns, msg = msgs[5]
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == ns
    assert tuple(msg.name) == NAMES
    expected = np.gradient(MOTIONS[0].positions, 1 / 30.0, axis=0)[5]
    np.testing.assert_allclose(msg.velocity, expected, rtol=1e-12)


def test_joints_are_matched_by_name_in_any_order_extras_ignored(tmp_path):
    order = list(NAMES[::-1]) + ['l_gripper']
    q = MOTIONS[0].positions
    messages = [(10**9 + i * 10**9 // 30,
                 joint_state_bytes(10**9 + i * 10**9 // 30, order,
                                   np.append(q[i][::-1], 7.0), np.zeros(21)))
                for i in range(len(q))]
    (motion,) = load_bag(raw_bag(tmp_path / 'bag', messages), label='given')
    assert motion.label == 'given'
    np.testing.assert_allclose(motion.positions, q, atol=1e-9)


def test_a_missing_joint_is_an_error_naming_it(tmp_path):
    names = [n for n in NAMES if n != 'r_knee']
    messages = [(10**9, joint_state_bytes(10**9, names, np.zeros(19), np.zeros(19)))]
    with pytest.raises(BagError, match="lacks joint 'r_knee'"):
        load_bag(raw_bag(tmp_path / 'bag', messages))


def test_irregular_stamps_are_resampled_to_the_rate(tmp_path):
    rng = np.random.default_rng(4)
    times = 1.0 + np.cumsum(rng.uniform(0.005, 0.05, size=120))
    positions = np.outer(times, np.linspace(-1, 1, 20))          # linear in time
    messages = [(int(round(t * 1e9)), joint_state_bytes(int(round(t * 1e9)), NAMES, p, p))
                for t, p in zip(times, positions)]
    (motion,) = load_bag(raw_bag(tmp_path / 'bag', messages), rate=25.0)
    grid = round(times[0] * 1e9) / 1e9 + np.arange(len(motion)) / 25.0
    np.testing.assert_allclose(motion.positions, np.outer(grid, np.linspace(-1, 1, 20)),
                               atol=1e-8)
    assert motion.duration <= times[-1] - times[0]


def test_missing_and_foreign_paths_are_clear_errors(tmp_path):
    with pytest.raises(BagError, match='no such bag'):
        load_bag(tmp_path / 'nothing')
    (tmp_path / 'plain').mkdir()
    with pytest.raises(BagError, match='cannot read bag'):
        load_bag(tmp_path / 'plain')


def test_corrupt_metadata_is_a_clear_error(tmp_path):
    write_bag(MOTIONS, tmp_path / 'bag')
    (tmp_path / 'bag' / 'metadata.yaml').write_text('rosbag2_bagfile_information: [oops')
    with pytest.raises(BagError, match='cannot read bag'):
        load_bag(tmp_path / 'bag')


@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_truncated_storage_file_is_a_clear_error(tmp_path, storage):
    write_bag(MOTIONS, tmp_path / 'bag', storage=storage)
    (data,) = [p for p in (tmp_path / 'bag').iterdir() if p.suffix in ('.db3', '.mcap')]
    data.write_bytes(data.read_bytes()[:len(data.read_bytes()) // 3])
    with pytest.raises(BagError) as info:
        load_bag(tmp_path / 'bag')
    assert str(tmp_path / 'bag') in str(info.value)


def test_wrong_type_missing_topic_and_garbage_messages_are_errors(tmp_path):
    text = bytes(typestore().serialize_cdr(typestore().types['std_msgs/msg/String'](data='x'),
                                           'std_msgs/msg/String'))
    wrong = raw_bag(tmp_path / 'wrong', [(1, text)], msgtype='std_msgs/msg/String')
    with pytest.raises(BagError, match='has type std_msgs/msg/String'):
        load_bag(wrong)
    with pytest.raises(BagError, match="no topic '/robot/joints'"):
        load_bag(wrong, topic='/robot/joints')
    garbage = raw_bag(tmp_path / 'garbage', [(1, b'\x00\x01\x00\x00\xff\xff')])
    with pytest.raises(BagError, match='cannot be decoded'):
        load_bag(garbage)


def test_writer_refuses_to_overwrite_and_mixed_rates(tmp_path):
    write_bag(MOTIONS, tmp_path / 'bag')
    with pytest.raises(BagError, match='exists'):
        write_bag(MOTIONS, tmp_path / 'bag')
    with pytest.raises(ValueError, match='rate'):
        write_bag([MOTIONS[0], synthetic('x', 5, 9, rate=60.0)], tmp_path / 'other')
    assert not (tmp_path / 'other').exists()


def test_mocap2bag_on_a_bad_take_exits_2_and_writes_nothing(tmp_path, capsys):
    root = tmp_path / 'data'
    (root / 'asf').mkdir(parents=True)
    (root / 'bend').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', root / 'asf' / 'tiny.asf')
    lines = (FIXTURES / 'tiny_still.amc').read_text().splitlines()
    (root / 'bend' / 'tiny_ok.amc').write_text('\n'.join(lines) + '\n')
    (root / 'bend' / 'tiny_cut.amc').write_text('\n'.join(lines[:-4]) + '\n')
    assert mocap2bag.main([str(root), '--out', str(tmp_path / 'bag')]) == 2
    err = capsys.readouterr().err
    assert 'tiny_cut.amc' in err and 'truncated' in err
    assert not (tmp_path / 'bag').exists()


def test_mocap2bag_writes_class_folders_and_single_takes(tmp_path, capsys):
    (tmp_path / 'asf').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', tmp_path / 'asf' / 'tiny.asf')
    (tmp_path / 'bend').mkdir()
    shutil.copy(FIXTURES / 'tiny_still.amc', tmp_path / 'bend' / 'tiny_a.amc')
    take = tmp_path / 'bend' / 'tiny_a.amc'
    assert mocap2bag.main([str(tmp_path / 'bend'), str(take), '--out', str(tmp_path / 'b'),
                           '--rate', '60', '--storage', 'mcap']) == 0
    assert 'wrote 2 takes' in capsys.readouterr().out
    assert [r['label'] for r in read_takes(tmp_path / 'b')] == ['bend', 'bend']
    assert [len(m) for m in load_bag(tmp_path / 'b', rate=60.0)] == [2, 2]


def test_tools_answer_help():
    for tool in ('mocap2bag', 'replay'):
        out = subprocess.run([sys.executable, '-m', f'fhmm_ros.tools.{tool}', '--help'],
                             capture_output=True, text=True, timeout=60)
        assert out.returncode == 0 and 'usage' in out.stdout, out.stderr


@pytest.fixture(scope='module')
def hdm05_motions(hdm05_root):
    dataset = load_dataset(hdm05_root)
    return [m for label in dataset for m in dataset[label]]


@pytest.mark.slow
@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_hdm05_dataset_round_trips_through_a_bag(hdm05_motions, tmp_path, storage):
    write_bag(hdm05_motions, tmp_path / 'bag', storage=storage)
    back = load_bag(tmp_path / 'bag')
    assert [m.label for m in back] == [m.label for m in hdm05_motions]
    assert all(a.positions.shape == b.positions.shape for a, b in zip(hdm05_motions, back))
    error = max(np.abs(a.positions - b.positions).max() for a, b in zip(hdm05_motions, back))
    assert error <= 1e-9
    takes = read_takes(tmp_path / 'bag')
    assert [t['source'] for t in takes] == [m.source for m in hdm05_motions]
    print(f'\n{storage}: {len(back)} takes, {sum(map(len, back))} frames, '
          f'max round-trip error {error:.3g} rad; first take {json.dumps(takes[0])}')


def test_mocap2bag_on_an_hdm05_class_equals_load_dataset(hdm05_root, hdm05_motions, tmp_path):
    folder = hdm05_root / 'squat1Reps'
    assert mocap2bag.main([str(folder), '--out', str(tmp_path / 'bag')]) == 0
    expected = [m for m in hdm05_motions if m.label == 'squat1Reps']
    back = load_bag(tmp_path / 'bag')
    assert len(back) == len(expected) == 36
    for a, b in zip(expected, back):
        np.testing.assert_allclose(b.positions, a.positions, rtol=0, atol=1e-9)


@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_a_gapped_bag_equals_the_back_to_back_one_but_for_the_stamps(tmp_path, storage):
    from fhmm_ros.tools.mocap2bag import write_gapped_bag
    plain = write_bag(MOTIONS, tmp_path / 'plain', storage=storage)
    gapped = write_gapped_bag(MOTIONS, tmp_path / 'gapped', 1.5, storage=storage)
    assert read_takes(tmp_path / 'gapped') == gapped
    for k in range(1, len(MOTIONS)):   # the next take starts 1.5 s after the last frame
        assert gapped[k]['start_ns'] - gapped[k - 1]['end_ns'] == 1_500_000_000
    for a, b in zip(plain, gapped):
        assert {**a, 'start_ns': 0, 'end_ns': 0} == {**b, 'start_ns': 0, 'end_ns': 0}
        assert a['end_ns'] - a['start_ns'] == b['end_ns'] - b['start_ns']

    def messages(path):
        with Reader(path) as reader:
            return [(c.topic, ns, bytes(raw)) for c, ns, raw in reader.messages()]
    ours, theirs = messages(tmp_path / 'gapped'), messages(tmp_path / 'plain')
    assert [t for t, _, _ in ours] == [t for t, _, _ in theirs]
    back = load_bag(tmp_path / 'gapped', rate=30.0)
    for original, loaded in zip(MOTIONS, back):
        np.testing.assert_array_equal(loaded.positions, original.positions)
    # within a take, the payloads are write_bag's but for the header stamp
    typ = typestore()
    for (topic, _, a), (_, _, b) in zip(ours, theirs):
        if topic == JOINT_TOPIC:
            ma, mb = (typ.deserialize_cdr(x, JOINT_TYPE) for x in (a, b))
            np.testing.assert_array_equal(ma.position, mb.position)
            np.testing.assert_array_equal(ma.velocity, mb.velocity)
        else:
            assert a == b
    # gap 0 through the tool is write_bag itself
    assert mocap2bag.main.__doc__ and mocap2bag.parser().parse_args(
        ['x', '--out', 'y']).gap == 0.0


def test_mocap2bag_gap_option(tmp_path, capsys):
    (tmp_path / 'asf').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', tmp_path / 'asf' / 'tiny.asf')
    (tmp_path / 'bend').mkdir()
    for name in ('tiny_a.amc', 'tiny_b.amc'):
        shutil.copy(FIXTURES / 'tiny_still.amc', tmp_path / 'bend' / name)
    assert mocap2bag.main([str(tmp_path / 'bend'), '--out', str(tmp_path / 'b'),
                           '--gap', '2']) == 0
    assert '2 s between takes' in capsys.readouterr().out
    first, second = read_takes(tmp_path / 'b')
    assert second['start_ns'] - first['end_ns'] == 2_000_000_000
    with pytest.raises(SystemExit):
        mocap2bag.main([str(tmp_path / 'bend'), '--out', str(tmp_path / 'c'), '--gap', '-1'])


def test_mocap2bag_writes_the_tilt_by_default_and_load_bag_reads_it(tmp_path, capsys):
    (tmp_path / 'asf').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', tmp_path / 'asf' / 'tiny.asf')
    (tmp_path / 'bend').mkdir()
    shutil.copy(FIXTURES / 'tiny_still.amc', tmp_path / 'bend' / 'tiny_a.amc')
    assert mocap2bag.main([str(tmp_path / 'bend'), '--out', str(tmp_path / 'b'),
                           '--rate', '120']) == 0     # the tilt is written by default
    (plain,) = load_bag(tmp_path / 'b', rate=120.0)
    (tilted,) = load_bag(tmp_path / 'b', rate=120.0, tilt=True)
    assert tilted.joint_names == plain.joint_names + ('body_tilt_x', 'body_tilt_y')
    np.testing.assert_allclose(tilted.positions[:, -2:], 0.0, atol=1e-12)   # upright
    np.testing.assert_array_equal(tilted.positions[:, :-2], plain.positions)
    assert mocap2bag.main([str(tmp_path / 'bend'), '--out', str(tmp_path / 'c'),
                           '--no-tilt']) == 0
    with pytest.raises(BagError, match='body_tilt_x'):
        load_bag(tmp_path / 'c', rate=120.0, tilt=True)
    # if_present: the channels when the bag has them, else the joints alone
    (maybe,) = load_bag(tmp_path / 'b', rate=120.0, tilt=IF_PRESENT)
    assert maybe.joint_names == tilted.joint_names
    (maybe,) = load_bag(tmp_path / 'c', rate=120.0, tilt=IF_PRESENT)
    assert maybe.joint_names == plain.joint_names
    with pytest.raises(ValueError, match='tilt must be'):
        load_bag(tmp_path / 'c', tilt='yes')
