"""Training takes replayed faster and slower (training.tempo, train --speeds, LOPO +x)."""
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.mocap import Motion
from fhmm_ros.tools import train
from fhmm_ros.training import build, tempo
import numpy as np
import pytest

JOINTS = ('a', 'b')


def take(name, frames, label='wave', phase=0.0):
    """Return a smooth two-joint take at 30 Hz."""
    t = np.arange(frames)[:, None] / 30.0
    X = np.hstack([np.sin(2 * np.pi * t + phase), 0.3 * t])
    return name, Motion(joint_names=JOINTS, positions=X, rate=30.0, label=label, source=name)


def test_a_replay_is_the_take_played_faster_or_slower_at_its_own_rate():
    ramp = Motion(joint_names=('a',), positions=np.arange(41.0)[:, None], rate=30.0)
    fast, slow = tempo.replayed(ramp, 2.0), tempo.replayed(ramp, 0.5)
    assert (len(fast), len(slow)) == (21, 81) and fast.rate == slow.rate == 30.0
    np.testing.assert_allclose(fast.positions[:, 0], 2.0 * np.arange(21))   # twice the slope
    np.testing.assert_allclose(slow.positions[:, 0], 0.5 * np.arange(81))   # half of it
    assert fast.positions[-1, 0] == slow.positions[-1, 0] == 40.0          # the same motion


def test_replays_are_named_after_their_take_and_too_short_ones_left_out():
    items = [take('long', 60), take('short', 24)]
    out = tempo.with_tempos(items, [1.25, 0.8], min_frames=20)
    assert [n for n, _ in out] == ['long', 'short', 'long@x0.8', 'short@x0.8', 'long@x1.25']
    assert [len(m) for _, m in out] == [60, 24, 74, 29, 48]        # short@x1.25: 19 frames
    assert out[0][1] is items[0][1]                                # the takes themselves first
    for bad in ([], [1.0], [0.0], [-2.0], [float('nan')], [float('inf')]):
        with pytest.raises(ValueError, match='positive factors other than 1'):
            tempo.check_speeds(bad)
    assert tempo.check_speeds([1.25, 0.8, 1.25]) == (0.8, 1.25)


def test_a_library_trained_at_speeds_is_one_trained_on_the_replays_themselves(tmp_path):
    data = {'wave': [take(f'w{k}', 40 + 5 * k, phase=k) for k in range(3)],
            'nod': [take(f'n{k}', 30 + 4 * k, 'nod', phase=-k) for k in range(3)]}
    kwargs = {'kind': 'hmm', 'states': 6, 'iterations': 4, 'progress': False,
              'min_covar': 1e-3, 'init': 'segments'}
    lib = build.train_library(data, tmp_path / 'tempo', speeds=[0.8, 1.25], **kwargs)
    spelled = {label: tempo.with_tempos(items, [0.8, 1.25], 6) for label, items in data.items()}
    twin = build.train_library(spelled, tmp_path / 'spelled', **kwargs)
    for m in load_library(tmp_path / 'tempo'):
        assert m.provenance['speeds'] == [0.8, 1.25]
        assert m.provenance['takes'] == [n for n, _ in data[m.label]]   # the takes, not replays
        np.testing.assert_allclose(m.model.means_, twin[m.label].model.means_, rtol=1e-12)
        np.testing.assert_allclose(m.model.transmat_, twin[m.label].model.transmat_,
                                   rtol=1e-12)
    plain = build.train_library(data, tmp_path / 'plain', **kwargs)
    assert 'speeds' not in plain['wave'].provenance
    assert not np.allclose(plain['wave'].model.means_, lib['wave'].model.means_)
    with pytest.raises(ValueError, match='speeds'):
        build.train_library(data, tmp_path / 'bad', speeds=[1.0], **kwargs)


def test_lopo_setting_train_tool_and_calibration_check(tmp_path, capsys):
    s = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+seg+x1.25,0.8'))
    assert s.speeds == (0.8, 1.25) and s.init == 'segments' and s.emission_dof == 10
    assert s.name.endswith('segments init, tempos x0.8/1.25, Student-t 10')
    assert s.record()['speeds'] == [0.8, 1.25] and lopo.Settings(**s.record()) == s
    assert 'speeds' not in lopo.Settings().record()
    args = s.train_arguments()
    assert args[args.index('--speeds') + 1:][:2] == ['0.8', '1.25']
    with pytest.raises(ValueError, match='other than 1'):
        lopo.parse_settings('hmm:20@0.03+x1')
    for bad in (['x', '--out', str(tmp_path / 'b'), '--select', 'bic'],
                ['--add', '--models', 'm', '--bag', 'b', '--label', 'x']):
        with pytest.raises(SystemExit):
            train.main([*bad, '--speeds', '0.8'])
        assert '--speeds trains' in capsys.readouterr().err
    takes = [('wave', n, 'bd', np.asarray(m.positions), m) for n, m in
             [take(f'HDM_bd_w{k}', 40, phase=k) for k in range(2)]]
    small = lopo.Settings(kind='hmm', chains=1, states=5, iterations=2, min_covar=0.01,
                          speeds=(0.8, 1.25))
    lib = lopo.train_models(takes, small, tmp_path / 'fold')
    lopo.check_trained_as(lib, small)
    with pytest.raises(ValueError, match='trained at speeds'):
        lopo.check_trained_as(lib, lopo.Settings(kind='hmm', chains=1, states=5,
                                                 iterations=2, min_covar=0.01))
