"""Which sources produced a result: the git commit of the package, the training code's hash."""
import functools
import hashlib
import pathlib
import subprocess

import numpy as np
import scipy

TRAINING_PACKAGES = ('core', 'training', 'library')   # what a trained library depends on
TRAINING_FILES = ('mocap/sides.py',)    # and, outside them, what mirrors takes (train --mirror)


def source_version():
    """Return the short commit of the fhmm_ros sources ('+dirty' with local changes), or None."""
    package = pathlib.Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=package, text=True,
                              capture_output=True, timeout=10).stdout.strip()
        dirty = subprocess.run(['git', 'status', '--porcelain', '--', '.'], cwd=package,
                               text=True, capture_output=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return (head + ('+dirty' if dirty else '')) or None


@functools.lru_cache(maxsize=1)
def training_code():
    """
    Return a hash (16 hex) of the code a trained model depends on.

    The sources of fhmm_ros.core, .training and .library, those of TRAINING_FILES, and the
    numpy and scipy versions: a change to any of them may change what EM returns, so a
    library cached under another hash was not made by this code. Broader than strictly
    needed (an engine change counts).
    """
    package = pathlib.Path(__file__).resolve().parent.parent
    digest = hashlib.sha256(f'numpy {np.__version__} scipy {scipy.__version__}'.encode())
    for sub in TRAINING_PACKAGES:
        for source in sorted((package / sub).glob('*.py')):
            digest.update(f'{sub}/{source.name}'.encode() + b'\0' + source.read_bytes() + b'\0')
    for name in TRAINING_FILES:
        digest.update(name.encode() + b'\0' + (package / name).read_bytes() + b'\0')
    return digest.hexdigest()[:16]
