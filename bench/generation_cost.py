"""
Start-up cost of the generator: the 11 default motions, before and now, in this process.

Before: greedy, low-pass, clamp, slew limit. Now: each method's path, then the shaping QP.

Usage: python bench/generation_cost.py [--repeat 3]
Prints seconds for all 11 motions (best of --repeat) and the ratio to the old pipeline.
"""
import argparse
import time

from fhmm_ros.core.trajectory import generate, limits_for, METHODS, path
from fhmm_ros.experiments.generation_eval import old_default
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot


def best_of(repeat, work):
    """Return the shortest wall time of `repeat` calls of work()."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def main(argv=None):
    """Time the pipelines and print a table."""
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument('--repeat', type=int, default=3)
    args = p.parse_args(argv)
    lib = load_library().without_tilt()     # the joints, as the robot and nodes see them
    lower, upper = limits_for(load_robot(), lib.joint_names)
    base = best_of(args.repeat, lambda: [old_default(m.model, lib.rate_hz, lower, upper)
                                         for m in lib])
    print(f'{"pipeline":<28} {"s (11 motions)":>15} {"ratio":>8}')
    print(f'{"greedy (before)":<28} {base:15.3f} {1.0:8.1f}')
    for method in METHODS:
        raw = best_of(args.repeat, lambda: [path(m.model, method, m.provenance) for m in lib])
        full = best_of(args.repeat, lambda: [
            generate(m.model, lib.rate_hz, lib.joint_names, lower, upper, method=method,
                     provenance=m.provenance) for m in lib])
        print(f'{method + " path":<28} {raw:15.3f} {raw / base:8.1f}')
        print(f'{method + " path + shaping":<28} {full:15.3f} {full / base:8.1f}')


if __name__ == '__main__':
    main()
