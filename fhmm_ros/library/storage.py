"""
Motion-model libraries on disk: the format, save, load, add, and the default library.

A library is a folder holding one ``.npz`` file of float64 arrays per motion model and an
``index.yaml`` describing them (label, type, chains and states, joint names, rate, training
provenance, licence, the file's SHA-256). Nothing read from disk can execute code: the index
is parsed with ``yaml.safe_load``, arrays with ``np.load(allow_pickle=False)``, the archive's
members and sizes are checked before any array is read, and an index entry may only name a
plain ``.npz`` file inside the folder. Every error is a LibraryError naming file and field.
"""
import hashlib
import importlib.resources
import io
import math
import os
import pathlib
import re
import tempfile
import zipfile

from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.features import FeatureMap, RECORD as FEATURES
from fhmm_ros.core.scoring import Emission, RECORD as EMISSION
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.library.models import Library, MotionModel
from fhmm_ros.library.validation import check_label, check_model, require, TYPES
import numpy as np
import yaml

SCHEMA_VERSION = 1
FORMAT = 'fhmm_ros-motion-library'
INDEX = 'index.yaml'
ARRAYS = ('startprob', 'transmat', 'means', 'covars')
MAX_INDEX_BYTES = 1 << 20
MAX_CHAIN_STATES = 64            # chains x states a model may have (scored online per frame)
MAX_JOINT_STATES = 100_000       # states ** chains
NPY_HEADER_SLACK = 4096          # bytes an .npy header may add to its array's data
_FILE_NAME = re.compile(r'^[A-Za-z0-9][A-Za-z0-9_.-]*\.npz$')
_ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)  # fixed member timestamps: same models, same bytes
# Top-level index keys with a meaning here; any other top-level key is a record (e.g. how a
# hybrid library chose its models) kept verbatim: optional, so schema 1 readers ignore them.
INDEX_KEYS = ('format', 'schema_version', 'description', 'attribution', 'models')


# -- paths ------------------------------------------------------------------------------------
def default_library_path():
    """Return the folder of the default library shipped inside the package."""
    return pathlib.Path(str(importlib.resources.files('fhmm_ros') / 'models' / 'default'))


def model_file_name(label):
    """Return a safe .npz file name for a label (non-portable characters become '_')."""
    stem = re.sub(r'[^A-Za-z0-9_.-]', '_', str(label)).lstrip('.-_') or 'model'
    return f'{stem[:100]}.npz'


def _model_path(folder, name, index_path, where):
    """Resolve an index entry's file name; refuse anything but a plain .npz in the folder."""
    if not isinstance(name, str) or not _FILE_NAME.match(name) or '..' in name:
        raise LibraryError(index_path, where,
                           f'{name!r} is not a plain .npz file name inside the library folder')
    path = folder / name
    try:
        resolved = path.resolve(strict=True)
    except OSError:
        raise LibraryError(path, where, 'file not found') from None
    if resolved.parent != folder.resolve() or not resolved.is_file():
        raise LibraryError(path, where, 'resolves outside the library folder (symlink?)')
    return path


# -- arrays -----------------------------------------------------------------------------------
def model_arrays(model):
    """Return the four parameter arrays of a fitted model as float64."""
    arrays = {'startprob': model.startprob_, 'transmat': model.transmat_,
              'means': model.means_, 'covars': model.covars_}
    return {k: np.ascontiguousarray(np.asarray(v, dtype=np.float64)) for k, v in arrays.items()}


def _expected_shapes(kind, chains, states, n_features):
    if kind == 'fhmm':
        M, N, D = chains, states, n_features
        return {'startprob': (M, N), 'transmat': (M, N, N), 'means': (M, N, D), 'covars': (D,)}
    N, D = states, n_features
    return {'startprob': (N,), 'transmat': (N, N), 'means': (N, D), 'covars': (N, D)}


def _npz_bytes(arrays):
    """Serialise arrays as an .npz (stored zip of .npy) with fixed timestamps: reproducible."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, 'w', compression=zipfile.ZIP_STORED) as archive:
        for key in ARRAYS:
            member = io.BytesIO()
            np.lib.format.write_array(member, arrays[key], allow_pickle=False)
            info = zipfile.ZipInfo(f'{key}.npy', date_time=_ZIP_EPOCH)
            info.external_attr = 0o644 << 16
            archive.writestr(info, member.getvalue())
    return buffer.getvalue()


def _read_npz(path, shapes):
    """Read and check the four arrays of one model file (members, sizes, dtype, shape)."""
    try:
        with zipfile.ZipFile(path) as archive:
            infos = archive.infolist()
            names = sorted(i.filename for i in infos)
            if names != sorted(f'{k}.npy' for k in ARRAYS):
                raise LibraryError(path, 'members', f'expected exactly {list(ARRAYS)} as .npy '
                                   f'members, found {names}')
            for info in infos:
                key = info.filename[:-4]
                limit = 8 * int(np.prod(shapes[key])) + NPY_HEADER_SLACK
                if info.flag_bits & 0x1:
                    raise LibraryError(path, key, 'encrypted archive member')
                if info.file_size > limit:
                    raise LibraryError(path, key, f'member of {info.file_size} bytes, more than '
                                       f'an array of shape {shapes[key]} needs ({limit})')
    except zipfile.BadZipFile as exc:
        raise LibraryError(path, None, f'not a valid .npz archive ({exc})') from None
    except OSError as exc:
        raise LibraryError(path, None, f'cannot read: {exc.strerror or exc}') from None
    arrays = {}
    try:
        with np.load(path, allow_pickle=False) as npz:
            for key in ARRAYS:
                try:
                    array = npz[key]
                except ValueError as exc:   # object arrays need pickle: refused
                    raise LibraryError(path, key, f'refused: {exc}') from None
                if array.dtype != np.float64:
                    raise LibraryError(path, key, f'dtype must be float64, got {array.dtype}')
                if array.shape != shapes[key]:
                    raise LibraryError(path, key, f'shape must be {shapes[key]}, '
                                       f'got {array.shape}')
                if not np.all(np.isfinite(array)):
                    raise LibraryError(path, key, 'contains NaN or inf')
                arrays[key] = array
    except LibraryError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise LibraryError(path, None, f'cannot read arrays: {exc}') from None
    return arrays


def build_model(kind, chains, states, topology, arrays):
    """Return a core model of the given kind with its parameters set from arrays."""
    if kind == 'fhmm':
        model = FactorialHMM(n_chains=chains, n_states=states, topology=topology)
    else:
        model = GaussianHMM(n_states=states, topology=topology)
    model.startprob_ = arrays['startprob']
    model.transmat_ = arrays['transmat']
    model.means_ = arrays['means']
    model.covars_ = arrays['covars']
    return model


def sha256_of(path):
    """Return the hex SHA-256 of a file."""
    digest = hashlib.sha256()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 16), b''):
            digest.update(block)
    return digest.hexdigest()


# -- index ------------------------------------------------------------------------------------
def _read_index(folder):
    index_path = folder / INDEX
    try:
        if index_path.stat().st_size > MAX_INDEX_BYTES:
            raise LibraryError(index_path, None, f'index larger than {MAX_INDEX_BYTES} bytes')
        text = index_path.read_text(encoding='utf-8')
    except FileNotFoundError:
        raise LibraryError(index_path, None, 'no library index here (is this a model '
                           'library folder?)') from None
    except (OSError, UnicodeDecodeError) as exc:
        raise LibraryError(index_path, None, f'cannot read: {exc}') from None
    try:
        index = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise LibraryError(index_path, None, f'invalid YAML: {exc}') from None
    if not isinstance(index, dict):
        raise LibraryError(index_path, None, 'expected a mapping at the top level')
    if index.get('format') != FORMAT:
        raise LibraryError(index_path, 'format', f'expected {FORMAT!r}, got '
                           f'{index.get("format")!r}')
    version = index.get('schema_version')
    if version != SCHEMA_VERSION or isinstance(version, bool):
        raise LibraryError(index_path, 'schema_version', f'this fhmm_ros reads schema '
                           f'{SCHEMA_VERSION}, the index says {version!r}')
    entries = index.get('models')
    if not isinstance(entries, list) or not entries:
        raise LibraryError(index_path, 'models', 'expected a non-empty list of models')
    return index_path, index, entries


def _load_entry(folder, index_path, i, entry):
    where = f'models[{i}]'
    if not isinstance(entry, dict):
        raise LibraryError(index_path, where, f'expected a mapping, got {entry!r}')
    label = check_label(require(entry, 'label', str, index_path, where), index_path,
                        f'{where}.label')
    where = f'models[{i}] ({label})'
    kind = require(entry, 'type', str, index_path, where)
    if kind not in TYPES:
        raise LibraryError(index_path, f'{where}.type', f'expected one of {TYPES}, got {kind!r}')
    chains = require(entry, 'chains', int, index_path, where)
    states = require(entry, 'states', int, index_path, where)
    if chains < 1 or states < 1 or kind == 'hmm' and chains != 1:
        raise LibraryError(index_path, f'{where}.chains', f'chains={chains}, states={states} '
                           f'do not describe a {kind}')
    if chains * states > MAX_CHAIN_STATES or states ** chains > MAX_JOINT_STATES:
        raise LibraryError(index_path, f'{where}.states', f'{chains} chains x {states} states '
                           'is beyond what the recognizer can score online')
    topology = require(entry, 'topology', str, index_path, where)
    if topology not in ('left-to-right', 'ergodic'):
        raise LibraryError(index_path, f'{where}.topology', f'unknown topology {topology!r}')
    names = require(entry, 'joint_names', list, index_path, where)
    if not names or not all(isinstance(n, str) and n for n in names) or \
            len(set(names)) != len(names):
        raise LibraryError(index_path, f'{where}.joint_names',
                           'expected a list of unique non-empty joint names')
    rate = require(entry, 'rate_hz', float, index_path, where)
    if not (math.isfinite(rate) and rate > 0):
        raise LibraryError(index_path, f'{where}.rate_hz', f'expected a positive rate, got {rate}')
    provenance = entry.get('provenance', {})
    if not isinstance(provenance, dict):
        raise LibraryError(index_path, f'{where}.provenance', 'expected a mapping')
    licence = require(entry, 'licence', str, index_path, where)
    digest = require(entry, 'sha256', str, index_path, where)
    try:
        features = FeatureMap.from_record(entry.get(FEATURES))
    except ValueError as exc:
        raise LibraryError(index_path, f'{where}.{FEATURES}', str(exc)) from None
    try:
        emission = Emission.from_record(entry.get(EMISSION))
    except ValueError as exc:
        raise LibraryError(index_path, f'{where}.{EMISSION}', str(exc)) from None
    path = _model_path(folder, entry.get('file'), index_path, f'{where}.file')
    if sha256_of(path) != digest.lower():
        raise LibraryError(path, 'sha256', 'file content does not match the index (corrupt or '
                           'modified; rebuild the library or update its index)')
    arrays = _read_npz(path, _expected_shapes(kind, chains, states,
                                              features.n_features(len(names))))
    model = build_model(kind, chains, states, topology, arrays)
    check_model(model, path)
    return MotionModel(label=label, model=model, joint_names=tuple(names), rate_hz=rate,
                       provenance=provenance, licence=licence, file=str(path),
                       features=features, emission=emission)


def load_library(path=None):
    """Load and validate a library folder (default: the one shipped with the package)."""
    folder = pathlib.Path(path) if path is not None else default_library_path()
    if not folder.is_dir():
        raise LibraryError(folder, None, 'not a folder')
    index_path, index, entries = _read_index(folder)
    models = [_load_entry(folder, index_path, i, e) for i, e in enumerate(entries)]
    attribution = None
    name = index.get('attribution')
    if name is not None:
        if not isinstance(name, str) or os.path.basename(name) != name or name.startswith('.'):
            raise LibraryError(index_path, 'attribution', f'{name!r} is not a plain file name')
        try:
            attribution = (folder / name).read_text(encoding='utf-8')
        except (OSError, UnicodeDecodeError) as exc:
            raise LibraryError(folder / name, 'attribution', f'cannot read: {exc}') from None
    records = {k: v for k, v in index.items() if k not in INDEX_KEYS}
    return Library(models, path=folder, attribution=attribution, records=records)


def _entry(m, file_name, digest):
    provenance = {k: _plain(v) for k, v in (m.provenance or {}).items()}
    entry = {'label': m.label, 'file': file_name, 'sha256': digest, 'type': m.kind,
             'chains': m.chains, 'states': m.states, 'topology': m.topology,
             'rate_hz': float(m.rate_hz), 'licence': m.licence,
             'joint_names': list(m.joint_names)}
    if m.features.to_record() is not None:      # positions only: the index as before
        entry[FEATURES] = m.features.to_record()
    if m.emission.to_record() is not None:      # Gaussian: the index as before
        entry[EMISSION] = m.emission.to_record()
    entry['provenance'] = provenance
    return entry


def _plain(value):
    """Turn numpy scalars and tuples into plain YAML-safe values."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, pathlib.PurePath):
        return str(value)
    return value


def _write_atomic(path, data):
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix='.' + path.name, suffix='.tmp')
    try:
        with os.fdopen(fd, 'wb') as f:
            f.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _check_records(records, folder):
    """Return records as plain YAML values; refuse keys the index itself uses."""
    records = dict(records or {})
    clash = sorted(set(records) & set(INDEX_KEYS))
    if clash:
        raise LibraryError(folder, 'records', f'keys {clash} are reserved for the index')
    return {str(k): _plain(v) for k, v in records.items()}


def _write_index(folder, index):
    header = ('# fhmm_ros motion-model library: one .npz of float64 arrays per model (read with\n'
              '# numpy allow_pickle=False). Written by fhmm_ros.library.save_library.\n')
    text = header + yaml.safe_dump(index, sort_keys=False, default_flow_style=None, width=99)
    _write_atomic(folder / INDEX, text.encode('utf-8'))


def save_library(path, models, attribution=None, description=None, records=None):
    """
    Write models (MotionModels) to a library folder; return the loaded-back Library.

    Files are written deterministically (same parameters, same bytes) and the index last, so
    a reader never sees an index naming files that are not complete yet. records: extra
    top-level index entries (plain data, e.g. how the models were chosen), kept verbatim.
    """
    folder = pathlib.Path(path)
    library = Library(models, path=folder, attribution=attribution)
    records = _check_records(records, folder)
    for m in library:
        check_label(m.label, folder, 'label')
        check_model(m.model, folder / model_file_name(m.label))
    names = [model_file_name(m.label) for m in library]
    if len(set(names)) != len(names):
        raise LibraryError(folder, 'label', f'labels map to clashing file names {names}')
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    for m, name in zip(library, names):
        data = _npz_bytes(model_arrays(m.model))
        _write_atomic(folder / name, data)
        entries.append(_entry(m, name, hashlib.sha256(data).hexdigest()))
    index = {'format': FORMAT, 'schema_version': SCHEMA_VERSION}
    if description:
        index['description'] = str(description)
    if attribution is not None:
        index['attribution'] = 'ATTRIBUTION.md'
        _write_atomic(folder / 'ATTRIBUTION.md', attribution.encode('utf-8'))
    index.update(records)
    index['models'] = entries
    _write_index(folder, index)
    return load_library(folder)


def add_models(path, models, records=None, provenance=None):
    """
    Add MotionModels to an existing library without touching its other model files.

    Only the new .npz files and the index are written; the existing entries are kept as they
    are, except that provenance {label: {key: value}} may add or replace provenance keys of
    existing models (never their parameters). records replace top-level records by key.
    Returns the loaded-back Library.
    """
    folder = pathlib.Path(path)
    old = load_library(folder)
    models = list(models)
    Library(list(old) + models, path=folder)    # refuses clashing labels, joints or rates
    index_path, index, entries = _read_index(folder)
    records = _check_records(records, folder)
    taken = {e['file'] for e in entries}
    new_entries = []
    for m in models:
        check_label(m.label, folder, 'label')
        name = model_file_name(m.label)
        if name in taken:
            raise LibraryError(folder / name, 'label', f'model {m.label!r} would overwrite a '
                               'file the index already names')
        taken.add(name)
        check_model(m.model, folder / name)
        data = _npz_bytes(model_arrays(m.model))
        new_entries.append((name, data, _entry(m, name, hashlib.sha256(data).hexdigest())))
    for label, extra in (provenance or {}).items():
        if label not in old:
            raise LibraryError(index_path, 'provenance', f'no model labelled {label!r}')
        entry = entries[old.labels.index(label)]
        entry['provenance'] = {**entry.get('provenance', {}), **_plain(extra)}
    for name, data, _ in new_entries:
        _write_atomic(folder / name, data)
    index.update(records)
    index['models'] = entries + [e for _, _, e in new_entries]
    index['models'] = index.pop('models')       # keep the model list last
    _write_index(folder, index)
    return load_library(folder)
