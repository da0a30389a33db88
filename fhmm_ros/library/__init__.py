"""
Motion-model libraries: labelled models at run time, and their folders on disk.

    lib = load_library()                       # the default HDM05 library shipped inside
    lib['squat1Reps'].model.score(X)           # X: (T, 20) joint positions in lib.joint_names

models      MotionModel and Library: what the recognizer, generator and classify score with
storage     the on-disk format: save_library, load_library, add_models, the default library
validation  what a model and an index entry must satisfy (scoreable magnitudes, labels)
errors      LibraryError, naming the file and the field
"""
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.library.models import Library, MotionModel
from fhmm_ros.library.storage import (add_models, ARRAYS, build_model, default_library_path,
                                      FORMAT, INDEX, INDEX_KEYS, load_library, MAX_INDEX_BYTES,
                                      model_arrays, model_file_name, NPY_HEADER_SLACK,
                                      save_library, SCHEMA_VERSION, sha256_of)
from fhmm_ros.library.validation import (check_model, MAX_ABS_MEAN, MAX_LABEL_CHARS,
                                         MIN_VARIANCE, RESERVED_LABELS, TYPES)

__all__ = ['add_models', 'ARRAYS', 'build_model', 'check_model', 'default_library_path',
           'FORMAT', 'INDEX', 'INDEX_KEYS', 'Library', 'LibraryError', 'load_library',
           'MAX_ABS_MEAN', 'MAX_INDEX_BYTES', 'MAX_LABEL_CHARS', 'MIN_VARIANCE', 'model_arrays',
           'model_file_name', 'MotionModel', 'NPY_HEADER_SLACK', 'RESERVED_LABELS',
           'save_library', 'SCHEMA_VERSION', 'sha256_of', 'TYPES']
