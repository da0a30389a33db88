"""
Training data: takes and rosbag2 bags in, checked and chosen labelled sequences out.

Every loader returns {label: [(take name, Motion)]}; prepare checks the takes of every label
(long enough for the model, one joint order, one rate) and draws the exemplars with a seed.
"""
import pathlib
import re
import sys
import zlib

from fhmm_ros.core.tilt import is_tilt, TILT_CHANNELS, tilt_columns
from fhmm_ros.core.topology import min_frames
from fhmm_ros.mocap.motion import Motion
import numpy as np

LICENCE_SECTION = '## Licence and attribution'


class TrainingError(ValueError):
    """Training data that cannot make a model (no takes, takes too short, mixed joints)."""


# -- data -------------------------------------------------------------------------------------
def is_bag(path):
    """Tell whether path is a rosbag2 folder (it has a metadata.yaml)."""
    return (pathlib.Path(path) / 'metadata.yaml').is_file()


def dataset_motions(root, rate, labels=None, tilt=False):
    """Load a dataset root as {label: [Motion]} (class folders of .amc takes; tilt: mocap)."""
    from fhmm_ros.mocap import find_skeleton, load_dataset, load_map, load_motion
    from fhmm_ros.mocap.asf import read_asf
    from fhmm_ros.mocap.dataset import class_folders, takes
    if not labels:
        return load_dataset(root, rate=rate, tilt=tilt)
    folders = {f.name: f for f in class_folders(root)}
    missing = sorted(set(labels) - set(folders))
    if missing:
        raise TrainingError(f'{root}: no class folders {missing}; it has {sorted(folders)}')
    skeletons, data, mapping = {}, {}, load_map()
    for name in sorted(set(labels)):
        data[name] = []
        for take in takes(folders[name]):
            asf = find_skeleton(take)
            if asf not in skeletons:
                skeletons[asf] = read_asf(asf)
            data[name].append(load_motion(take, rate=rate, label=name,
                                          skeleton=skeletons[asf], mapping=mapping, tilt=tilt))
    return data


def bag_motions(bags, label, rate, tilt=False):
    """Load bags as {label: [Motion]}: all under `label`, or by their recorded labels."""
    from fhmm_ros.mocap import load_bag
    data = {}
    for bag in bags:
        for k, motion in enumerate(load_bag(bag, rate=rate, label=label, tilt=tilt)):
            name = label if label is not None else motion.label
            if name is None:
                raise TrainingError(f'{bag}: frames without a recorded label; give --label')
            data.setdefault(name, []).append((f'{pathlib.Path(bag).name}[{k}]', motion))
    return data


def bag_folder_motions(root, rate, labels=None, tilt=False):
    """Load <root>/<label>/<bag>/ folders as {label: [Motion]}."""
    data = {}
    for folder in sorted(p for p in pathlib.Path(root).iterdir() if p.is_dir()):
        if labels and folder.name not in labels:
            continue
        bags = sorted(p for p in folder.iterdir() if is_bag(p))
        for name, items in bag_motions(bags, folder.name, rate, tilt).items():
            data.setdefault(name, []).extend(items)
    if not data:
        raise TrainingError(f'{root}: no <label>/<bag>/ folders with rosbag2 bags')
    return data


def with_tilt(data, wanted):
    """
    Return data {label: [(name, Motion)]} with the body tilt channels (core.tilt) or without.

    wanted: every take must carry them (TrainingError naming one that does not); else they
    are dropped where present, so a library observes the tilt only when asked to.
    """
    out = {}
    for label, items in data.items():
        out[label] = []
        for name, m in items:
            has = all(n in m.joint_names for n in TILT_CHANNELS)
            if wanted and not has:
                raise TrainingError(f'{label}: take {name} has no body tilt channels '
                                    f'{list(TILT_CHANNELS)} (.amc takes have them; a bag only '
                                    'if it recorded them)')
            out[label].append((name, m if wanted else joints_only(m)))
    return out


def joints_only(motion):
    """Return a Motion without its body tilt channels (itself if it has none)."""
    keep = [i for i, n in enumerate(motion.joint_names) if not is_tilt(n)]
    if len(keep) == len(motion.joint_names):
        return motion
    return Motion(tuple(motion.joint_names[i] for i in keep),
                  np.asarray(motion.positions)[:, keep], motion.rate, motion.label,
                  motion.source)


def load_source(source=None, bags=(), label=None, rate=30.0, labels=None, tilt=False):
    """
    Load a dataset folder, a folder of <label>/<bag>/, or bags: (data, name, licence, text).

    data is {label: [(take name, Motion)]}; licence and attribution text come from a
    dataset's README (None otherwise); labels keeps only those labels.
    """
    licence, attribution = None, None
    if bags:
        data = bag_motions(bags, label, rate, tilt)
        if labels:
            data = {k: v for k, v in data.items() if k in labels}
        return data, ', '.join(pathlib.Path(b).name for b in bags), None, None
    root = pathlib.Path(source)
    name = root.resolve().name
    if any(is_bag(p) for d in root.iterdir() if d.is_dir() for p in d.iterdir()):
        return bag_folder_motions(root, rate, labels, tilt), name, None, None
    data = {k: [(take_name(m), m) for m in v]
            for k, v in dataset_motions(root, rate, labels, tilt).items()}
    licence, attribution = licence_of(root)
    return data, name, licence, attribution


def take_name(motion):
    """Return the name a take is recorded under in the provenance (its file name)."""
    return pathlib.Path(str(motion.source)).name if motion.source else '<unnamed>'


def choose_exemplars(items, exemplars, seed, label):
    """Pick `exemplars` takes (int or 'all') by a seeded draw per label; keep name order."""
    if exemplars == 'all' or int(exemplars) >= len(items):
        return list(items)
    rng = np.random.default_rng([int(seed), zlib.crc32(label.encode('utf-8'))])
    keep = np.sort(rng.choice(len(items), size=int(exemplars), replace=False))
    return [items[i] for i in keep]


def licence_of(root):
    """Return (licence, attribution text) from a dataset README's licence section, if any."""
    readme = pathlib.Path(root) / 'README.md'
    if not readme.is_file():
        return None, None
    text = readme.read_text(encoding='utf-8', errors='replace')
    if LICENCE_SECTION not in text:
        return None, None
    section = text.split(LICENCE_SECTION, 1)[1].split('\n## ', 1)[0].strip()
    licence = 'CC-BY-SA-3.0' if 'CC BY-SA 3.0' in section else 'see ATTRIBUTION.md'
    first = text.strip().splitlines()[0].lstrip('# ').strip()
    attribution = (f'# Attribution\n\nThe models in this folder were trained on {first}.\n'
                   f'{LICENCE_SECTION}\n{section}\n')
    return licence, attribution


def check_takes(label, items, kind, states, topology, short_takes='error'):
    """
    Return (usable takes, names of skipped short takes); raise TrainingError when unusable.

    A take shorter than min_frames is an error naming it, or skipped with short_takes='skip'.
    """
    need = min_frames(states, topology)
    short = [name for name, motion in items if len(motion) < need]
    if short and short_takes != 'skip':
        name, motion = next((n, m) for n, m in items if n == short[0])
        raise TrainingError(f'{label}: take {name} has {len(motion)} frames; a '
                            f'{topology} {kind} with {states} states needs at least {need} '
                            f'(drop the take, use fewer --states or --short-takes skip)')
    usable = [(n, m) for n, m in items if len(m) >= need]
    if not usable:
        raise TrainingError(f'{label}: no takes to train on' +
                            (f' ({len(short)} shorter than {need} frames)' if short else ''))
    names = usable[0][1].joint_names
    for name, motion in usable:
        if motion.joint_names != names:
            raise TrainingError(f'{label}: take {name} has joints differing from '
                                f'{usable[0][0]}')
    return usable, short


def prepare(data, kind, states, topology, short_takes='error', exemplars='all', seed=0,
            who='train'):
    """
    Check and choose the takes of every label: ({label: takes}, {label: skipped}, rate).

    states is the most any model will have (left-to-right takes need one frame per state).
    """
    chosen, skipped = {}, {}
    for label, items in sorted(data.items()):
        usable, short = check_takes(label, items, kind, states, topology, short_takes)
        chosen[label] = choose_exemplars(usable, exemplars, seed, label)
        skipped[label] = short
        for name in short:
            print(f'{who}: warning: {label}: skipping take {name} (shorter than '
                  f'{min_frames(states, topology)} frames)', file=sys.stderr)
    rates = {m.rate for items in chosen.values() for _, m in items}
    if len(rates) != 1:
        raise TrainingError(f'takes come at different rates {sorted(rates)}')
    return chosen, skipped, float(rates.pop())


def observations(items, features=None):
    """Return the (T, F) arrays the models observe of takes [(take name, Motion)]."""
    if features is None:
        return [np.asarray(m.positions) for _, m in items]
    return [features.transform(m.positions, m.rate, tilt_columns(m.joint_names))
            for _, m in items]


def sequences_of(chosen, features=None):
    """Return {label: [(T, F) arrays]} of chosen {label: [(take name, Motion)]}."""
    return {label: observations(items, features) for label, items in chosen.items()}


def group_function(pattern):
    """Return take name -> its first regex group (None when it does not match), or None."""
    if not pattern:
        return None
    regex = re.compile(pattern)
    if regex.groups < 1:
        raise TrainingError(f'--group-by {pattern!r} needs a capture group, e.g. HDM_([a-z]+)_')

    def group(name):
        match = regex.search(str(name))
        return match.group(1) if match else None
    return group
