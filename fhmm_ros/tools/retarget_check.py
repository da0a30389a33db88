"""
Check how faithfully a dataset's takes are retargeted to the robot (fhmm_ros.mocap.fidelity).

    python -m fhmm_ros.tools.retarget_check ../shared/data/hdm05 --retarget map ik
    python -m fhmm_ros.tools.retarget_check ../shared/data/hdm05 --subset --performers bd
    python -m fhmm_ros.tools.retarget_check ../shared/data/hdm05 --arm-bound

Prints, per retargeting method, each segment's direction error p50/p95 (deg; the actor's own
forward kinematics against MuJoCo's at the retargeted angles), hand and ankle position errors
relative to limb length, the % of frames with a joint outside the limits and the largest joint
step between frames. With --arm-bound, instead: per arm, the best any retargeter can do
within the joint limits (fhmm_ros.mocap.arm_reach), the share of frames where no configuration
has both arm errors <= 25 deg, overall and per class, and how far the IK is from that bound.
Exit status 0, or 2 on bad input.
"""
import argparse
import collections
import pathlib
import sys
import time


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='retarget_check', description=__doc__.split('\n')[1])
    p.add_argument('root', help='dataset root: class folders of .amc takes, skeletons in asf/')
    p.add_argument('--retarget', nargs='+', choices=('ik', 'map'), default=['map', 'ik'],
                   help='methods to check (default: map ik)')
    p.add_argument('--rate', type=float, default=30.0, help='output frame rate, Hz (30)')
    p.add_argument('--subset', action='store_true',
                   help='only the first take of each class and performer')
    p.add_argument('--performers', nargs='+', default=None,
                   help='only takes whose skeleton stem ends with one of these (e.g. bd)')
    p.add_argument('--hand-weight', type=float, default=None,
                   help='IK weight of the hand position term (default: the library value)')
    p.add_argument('--arm-bound', action='store_true',
                   help='print the best arm errors any retargeter can reach, against the IK')
    p.add_argument('--arm-step', type=float, default=0.5,
                   help='shoulder grid step of --arm-bound, deg (its resolution; 0.5)')
    p.add_argument('--arm-threshold', type=float, default=25.0,
                   help='error threshold of --arm-bound, deg (25, the target of issue 11)')
    p.add_argument('--arm-unlimited', action='store_true',
                   help='--arm-bound with the arm joints free of their limits (full turns)')
    return p


def select_takes(root, subset=False, performers=None):
    """Return [(take, skeleton path)] of a dataset root, optionally one per class/performer."""
    from fhmm_ros.mocap.dataset import class_folders, find_skeleton, takes
    chosen = []
    for folder in class_folders(root):
        seen = collections.Counter()
        for take in takes(folder):
            asf = find_skeleton(take)
            who = asf.stem.split('_')[-1]
            if performers and who not in performers:
                continue
            if subset and seen[asf]:
                continue
            seen[asf] += 1
            chosen.append((take, asf))
    return chosen


def check(chosen, methods, rate, hand_weight=None, out=None):
    """Retarget each take by each method, return {method: summary} and print the table."""
    out = sys.stdout if out is None else out
    from fhmm_ros.mocap import fidelity, ik, load_motion
    from fhmm_ros.mocap.amc import read_amc
    from fhmm_ros.mocap.asf import read_asf
    solver = ik.IKRetargeter(hand_weight=hand_weight) if hand_weight is not None else None
    robot_fk = fidelity.RobotFK()
    skeletons, results, seconds = {}, {m: [] for m in methods}, dict.fromkeys(methods, 0.0)
    for take, asf in chosen:
        if asf not in skeletons:
            skeletons[asf] = read_asf(asf)
        amc = read_amc(take, skeletons[asf])
        for method in methods:
            start = time.perf_counter()
            motion = load_motion(take, rate=rate, skeleton=skeletons[asf], retarget=method,
                                 retargeter=solver)
            seconds[method] += time.perf_counter() - start
            results[method].append(fidelity.take_fidelity(amc, motion.positions, rate,
                                                          robot_fk=robot_fk))
    summaries = {m: fidelity.summarise(results[m]) for m in methods}
    print_table(summaries, out)
    for m in methods:
        print(f'{m}: load + retarget {seconds[m]:.1f} s for {summaries[m]["frames"]} frames '
              f'at {rate:g} Hz', file=out)
    return summaries


def check_arm_bound(chosen, rate, step_deg=0.5, hand_weight=None, out=None,
                    threshold=25.0, unlimited=False):
    """Bound each take's arm errors, compare the IK on the same frames; print, return summary."""
    out = sys.stdout if out is None else out
    from fhmm_ros.mocap import arm_reach, fidelity, ik, load_motion
    from fhmm_ros.mocap.amc import read_amc
    from fhmm_ros.mocap.asf import read_asf
    solver = ik.IKRetargeter(hand_weight=hand_weight) if hand_weight is not None else None
    robot_fk = fidelity.RobotFK()
    grids = {s: arm_reach.arm_grid(s, step_deg, tree=robot_fk.tree, robot=robot_fk.robot,
                                   unlimited=unlimited) for s in arm_reach.SIDES}
    skeletons, bounds, retargeted, seconds = {}, [], [], 0.0
    for take, asf in chosen:
        if asf not in skeletons:
            skeletons[asf] = read_asf(asf)
        amc = read_amc(take, skeletons[asf])
        motion = load_motion(take, rate=rate, skeleton=skeletons[asf], retarget='ik',
                             retargeter=solver)
        retargeted.append(fidelity.take_fidelity(amc, motion.positions, rate,
                                                 robot_fk=robot_fk))
        start = time.process_time()
        bounds.append(arm_reach.take_arm_bound(amc, rate, grids=grids,
                                               n_frames=len(motion.positions)))
        seconds += time.process_time() - start
    summary = arm_reach.summarise(bounds, retargeted, threshold)
    print('arm joints ' + ('free (full turns)' if unlimited else "within op3.yaml's limits"),
          file=out)
    print_arm_bound(summary, out)
    print(f'bound: {seconds:.1f} s CPU for {len(bounds)} takes', file=out)
    return summary


def print_arm_bound(summary, out=None):
    """Print the arm bound's figures per arm and the blocked share per class."""
    out = sys.stdout if out is None else out
    t = summary['threshold']
    arms = summary['arms']
    print(f'takes {summary["takes"]}; arm bound: min over arm angles q of max(upper arm, '
          f'forearm error), deg, resolution {arms["l"]["resolution"]:.2f}', file=out)
    rows = [('frames', 'frames', 'd'), (f'no q with both <= {t:g} (%)', 'blocked', '%'),
            (f'  surely (> {t:g} + res) (%)', 'surely_blocked', '%'),
            ('bound p50', 'bound_p50', 'f'), ('bound p95', 'bound_p95', 'f'),
            ('no p95 pair below', 'p95_floor', 'f'),
            ('at the bound: upper arm p95', 'at_bound_upper_p95', 'f'),
            ('at the bound: forearm p95', 'at_bound_forearm_p95', 'f'),
            ('IK max(up, fore) p50', 'ik_p50', 'f'),
            ('IK max(up, fore) p95', 'ik_p95', 'f'),
            (f'IK frames > {t:g} (%)', 'ik_blocked', '%'), ('IK - bound p50', 'gap_p50', 'f'),
            ('IK - bound p95', 'gap_p95', 'f'), ('IK below bound - res', 'below_bound', 'd')]
    print(f'{"figure":<30}' + ''.join(f'{s + " arm":>10}' for s in arms), file=out)
    for label, key, kind in rows:
        cells = [arms[s][key] for s in arms]
        text = [f'{100 * c:.1f}' if kind == '%' else f'{c:.1f}' if kind == 'f' else f'{c:d}'
                for c in cells]
        print(f'{label:<30}' + ''.join(f'{c:>10}' for c in text), file=out)
    for s, arm in arms.items():
        verdict = ('provably out of reach for any retargeter' if arm['provably_infeasible']
                   else 'not ruled out by the bound')
        print(f'{s} arm: both segments p95 <= {t:g} deg: {verdict}', file=out)
    print(f'{"class: no q with both <= " + format(t, "g") + " (%)":<30}'
          + ''.join(f'{s + " arm":>10}' for s in arms), file=out)
    for name, shares in summary['classes'].items():
        print(f'{name:<30}' + ''.join(f'{100 * shares[s]:>10.1f}' for s in arms), file=out)


def print_table(summaries, out=None):
    """Print the p50/p95 of every figure, one column pair per method."""
    out = sys.stdout if out is None else out
    methods = list(summaries)
    first = summaries[methods[0]]
    print(f'takes {first["takes"]}, frames {first["frames"]}', file=out)
    head = ''.join(f'{m + " p50":>10}{m + " p95":>10}' for m in methods)
    print(f'{"figure":<22}{head}', file=out)
    for key, value in first.items():
        if isinstance(value, tuple):
            unit = 'deg' if not key.endswith(('hand', 'ankle')) else 'limb'
            cells = ''.join(f'{summaries[m][key][0]:>10.3g}{summaries[m][key][1]:>10.3g}'
                            for m in methods)
            print(f'{key + " (" + unit + ")":<22}{cells}', file=out)
    print(f'{"outside limits (%)":<22}' + ''.join(f'{summaries[m]["outside_pct"]:>20.2f}'
                                                  for m in methods), file=out)
    print(f'{"max joint step (rad)":<22}' + ''.join(f'{summaries[m]["max_step"]:>20.3f}'
                                                    for m in methods), file=out)
    for m in methods:
        print(f'{m}: largest step in {pathlib.Path(summaries[m]["max_step_take"]).name}',
              file=out)


def main(argv=None):
    """Run the check; exit status 0, 2 on bad input."""
    args = parser().parse_args(argv)
    from fhmm_ros.mocap import MocapError
    try:
        chosen = select_takes(args.root, args.subset, args.performers)
        if not chosen:
            raise MocapError(args.root, None, 'no takes selected')
        if args.arm_bound:
            check_arm_bound(chosen, args.rate, args.arm_step, args.hand_weight,
                            threshold=args.arm_threshold, unlimited=args.arm_unlimited)
        else:
            check(chosen, args.retarget, args.rate, args.hand_weight)
    except (MocapError, ValueError) as exc:
        print(f'retarget_check: error: {exc}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
