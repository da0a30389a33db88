"""
Retargeting speed as a multiple of real time: IK (the default) vs the map, same takes, one run.

Times, per take, the retargeting alone from parsed ASF/AMC to joint angles at 30 Hz (parsing
the files is timed apart): IK = actor directions at 120 Hz, picked at 30 Hz, then solved per
30 Hz frame (what load_motion returns); map = the map at 120 Hz, then resampled to 30 Hz. The
ratio is seconds of motion (120 Hz input) per second of CPU, on one process and thread; the
best of `--repeat` runs per take is kept (the machine is shared).
Usage: python bench/retarget_speed.py [ROOT] [--takes 22] [--repeat 3]
"""
import argparse
import os
import time

for _var in ('OMP_NUM_THREADS', 'OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_var, '1')

from fhmm_ros.mocap import ik  # noqa: E402
from fhmm_ros.mocap.amc import read_amc  # noqa: E402
from fhmm_ros.mocap.asf import read_asf  # noqa: E402
from fhmm_ros.mocap.retarget import load_map, retarget  # noqa: E402
from fhmm_ros.mocap.timebase import resample_regular, unwrap  # noqa: E402
from fhmm_ros.tools.retarget_check import select_takes  # noqa: E402


def best_of(repeat, function):
    """Return the smallest CPU time (process_time) of `repeat` calls of function()."""
    best = float('inf')
    for _ in range(repeat):
        start = time.process_time()
        function()
        best = min(best, time.process_time() - start)
    return best


def main(argv=None):
    """Print the seconds and the ratio to real time of both retargeters."""
    p = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    p.add_argument('root', nargs='?', default='../shared/data/hdm05')
    p.add_argument('--takes', type=int, default=22, help='takes (one per class/performer)')
    p.add_argument('--repeat', type=int, default=3)
    args = p.parse_args(argv)
    chosen = select_takes(args.root, subset=True)[:args.takes]
    mapping = load_map()
    solver = ik.default_retargeter()
    skeletons, totals = {}, {'parse': 0.0, 'ik': 0.0, 'map': 0.0}
    seconds_of_motion = 0.0
    for take, asf in chosen:
        if asf not in skeletons:
            skeletons[asf] = read_asf(asf)
        start = time.process_time()
        amc = read_amc(take, skeletons[asf])
        totals['parse'] += time.process_time() - start
        seconds_of_motion += amc.n_frames / 120.0
        totals['ik'] += best_of(args.repeat, lambda: ik.retarget_ik(amc, 30.0, 120.0, solver))
        totals['map'] += best_of(args.repeat, lambda: unwrap(resample_regular(
            retarget(amc, mapping), 120.0, 30.0)))
    print(f'{len(chosen)} takes, {seconds_of_motion:.1f} s of motion at 120 Hz -> 30 Hz')
    print(f'parse ASF/AMC: {totals["parse"]:.2f} s CPU '
          f'({seconds_of_motion / totals["parse"]:.0f}x real time)')
    for name in ('ik', 'map'):
        with_parse = seconds_of_motion / (totals[name] + totals['parse'])
        print(f'{name:>4}: {totals[name]:.2f} s CPU, {seconds_of_motion / totals[name]:.1f}x '
              f'real time (with parsing {with_parse:.1f}x)')
    print(f'ik / map time: {totals["ik"] / totals["map"]:.1f}')


if __name__ == '__main__':
    main()
