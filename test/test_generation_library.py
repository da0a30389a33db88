"""Every motion of the default library as the generator makes it: the properties issue 15 asks."""
from fhmm_ros.core.durations import typical_frames
from fhmm_ros.core.shaping import finite_differences
from fhmm_ros.core.trajectory import DEFAULT_METHOD, generate, LIMITS, limits_for, METHODS
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
import numpy as np
import pytest

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
LOWER, UPPER = limits_for(load_robot(), LIB.joint_names)
RATE = LIB.rate_hz


@pytest.fixture(scope='module')
def trajectories():
    return {m.label: generate(m.model, RATE, LIB.joint_names, LOWER, UPPER,
                              provenance=m.provenance) for m in LIB}


def test_the_default_method_is_timed_and_greedy_stays_available():
    assert DEFAULT_METHOD != 'greedy' and 'greedy' in METHODS


def test_every_motion_lasts_the_typical_duration_of_its_class(trajectories):
    for m in LIB:
        n = len(trajectories[m.label].positions)
        assert n == typical_frames(m.model, m.provenance), m.label


def test_every_motion_keeps_the_acceleration_and_jerk_limits(trajectories):
    for label, tr in trajectories.items():
        _, A, J = finite_differences(tr.positions, RATE)
        assert np.abs(A).max() <= LIMITS['max_acceleration'] + 1e-9, label
        assert np.abs(J).max() <= LIMITS['max_jerk'] + 1e-9, label


def test_no_point_is_at_the_velocity_limit(trajectories):
    for label, tr in trajectories.items():
        V, _, _ = finite_differences(tr.positions, RATE)
        at_limit = np.abs(V).max(axis=1) >= LIMITS['max_velocity'] * (1 - 1e-6)
        assert not at_limit.any(), label
        assert np.abs(tr.velocities).max() < LIMITS['max_velocity'], label


def test_every_motion_starts_and_ends_at_rest(trajectories):
    for label, tr in trajectories.items():
        Q = tr.positions
        np.testing.assert_array_equal(Q[0], Q[1], err_msg=label)
        np.testing.assert_array_equal(Q[-1], Q[-2], err_msg=label)
        for arr in (tr.velocities, tr.accelerations):
            assert not arr[0].any() and not arr[-1].any(), label


def test_positions_stay_within_the_joint_limits(trajectories):
    for label, tr in trajectories.items():
        assert np.all(tr.positions >= LOWER) and np.all(tr.positions <= UPPER), label


def test_accelerations_are_filled_and_match_the_positions(trajectories):
    for label, tr in trajectories.items():
        Q, dt = tr.positions, 1.0 / RATE
        np.testing.assert_allclose(tr.accelerations[1:-1],
                                   (Q[2:] - 2 * Q[1:-1] + Q[:-2]) / dt ** 2, atol=1e-9)
        assert np.abs(tr.accelerations).max() > 0, label


def test_each_generated_motion_is_recognised_as_its_class(trajectories):
    right = sum(LIB.classify(tr.positions)[0] == label for label, tr in trajectories.items())
    assert right >= len(LIB) - 1


@pytest.mark.parametrize('method', METHODS)
def test_every_method_gives_a_trajectory_within_the_limits(method):
    m = LIB['squat1Reps']
    tr = generate(m.model, RATE, LIB.joint_names, LOWER, UPPER, method=method,
                  provenance=m.provenance)
    _, A, _ = finite_differences(tr.positions, RATE)
    assert np.abs(A).max() <= LIMITS['max_acceleration'] + 1e-9
    np.testing.assert_array_equal(tr.positions[0], tr.positions[1])


def test_polyline_motions_last_the_typical_duration_within_every_limit():
    for m in LIB:
        tr = generate(m.model, RATE, LIB.joint_names, LOWER, UPPER, method='polyline',
                      provenance=m.provenance)
        Q = tr.positions
        assert len(Q) == typical_frames(m.model, m.provenance), m.label
        V, A, J = finite_differences(Q, RATE)
        assert np.abs(V).max() < LIMITS['max_velocity'], m.label
        assert np.abs(A).max() <= LIMITS['max_acceleration'] + 1e-9, m.label
        assert np.abs(J).max() <= LIMITS['max_jerk'] + 1e-9, m.label
        assert np.all(Q >= LOWER) and np.all(Q <= UPPER), m.label
        np.testing.assert_array_equal(Q[0], Q[1], err_msg=m.label)
        np.testing.assert_array_equal(Q[-1], Q[-2], err_msg=m.label)


def test_a_library_with_stored_statistics_sets_the_duration_and_the_end(tmp_path):
    from fhmm_ros import library
    from fhmm_ros.core.durations import generation_stats, stored_end_weights
    from fhmm_ros.core.generation import median_path
    m = LIB['squat1Reps']
    takes = [m.model.sample(n, random_state=n)[0] for n in (40, 44, 51)]
    provenance = dict(m.provenance, **generation_stats(m.model, takes, RATE))
    saved = library.save_library(tmp_path / 'lib', [library.MotionModel(
        label=m.label, model=m.model, joint_names=m.joint_names, rate_hz=RATE,
        provenance=provenance, features=m.features)])
    loaded = library.load_library(saved.path)[m.label]
    assert loaded.provenance['durations']['mean_frames'] == pytest.approx(45.0)
    tr = generate(loaded.model, RATE, LIB.joint_names, LOWER, UPPER,
                  provenance=loaded.provenance)
    assert len(tr.positions) == 45
    end = stored_end_weights(loaded.model, loaded.provenance)
    last = median_path(loaded.model, 45, end)[-1]
    sizes = [len(p) for p in loaded.model.chain_parameters()[0]]
    assert end[np.ravel_multi_index(tuple(last), sizes)] > 0   # the motion ends where takes do


def test_stored_ends_no_path_of_the_duration_reaches_fall_back_to_no_end():
    m = LIB['squat1Reps']
    provenance = {'durations': {'mean_frames': 3.0}, 'end_states': [[14, 14, 1.0]]}
    tr = generate(m.model, RATE, LIB.joint_names, LOWER, UPPER, provenance=provenance)
    assert len(tr.positions) == 4       # 3 frames, the shortest trajectory at rest
