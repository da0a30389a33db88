"""The package's import graph has no circle, and no module reads another's private names."""
import ast
import pathlib

import fhmm_ros

PACKAGE = pathlib.Path(fhmm_ros.__file__).resolve().parent
# Reads of a private name outside its own module, each with the reason it is tolerated:
ALLOWED_PRIVATE = set()   # no module reads another object's private names


PACKAGES = {'.'.join(p.parent.relative_to(PACKAGE.parent).parts)
            for p in PACKAGE.rglob('__init__.py')}


def modules():
    """Return {module name: parsed tree} of every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix('').parts)
        if parts[-1] == '__init__':
            parts = parts[:-1]
        out['.'.join(parts)] = ast.parse(path.read_text(encoding='utf-8'), str(path))
    return out


def imported(name, tree, known):
    """Return the package modules a module imports (anywhere in it, lazy imports too)."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:                 # from .x import y: relative to the module's package
                package = name if name in PACKAGES else name.rpartition('.')[0]
                parts = package.split('.')[:len(package.split('.')) - node.level + 1]
                base = '.'.join(parts + ([node.module] if node.module else []))
            targets = [f'{base}.{a.name}' for a in node.names] + [base]
        else:
            continue
        for target in targets:
            while target and target not in known:
                target = target.rpartition('.')[0]
            if target and target != name:
                found.add(target)
    return found


def cycles(graph):
    """Return the import circles of a graph {module: imported modules} (Tarjan's SCCs > 1)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_sees_a_circle_and_a_clean_graph():
    assert cycles({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': {'a'}}) == [['a', 'b', 'c']]
    assert cycles({'a': {'b'}, 'b': set(), 'c': {'a', 'b'}}) == []


def test_the_package_import_graph_has_no_circle():
    trees = modules()
    graph = {name: {m for m in imported(name, tree, trees)
                    if not name.startswith(m + '.')}     # a package's own __init__ is no edge
             for name, tree in trees.items()}
    assert len(graph) > 40 and graph['fhmm_ros.tools.train']      # the walk saw the package
    assert 'fhmm_ros.training.build' in graph['fhmm_ros.tools.train']
    assert 'fhmm_ros.mocap.amc' in graph['fhmm_ros.mocap.dataset']    # relative imports too
    assert cycles(graph) == []


def test_the_training_layer_sits_below_the_tools_and_above_core_and_library():
    trees = modules()
    graph = {name: imported(name, tree, trees) for name, tree in trees.items()}
    for name, deps in graph.items():
        if name.startswith(('fhmm_ros.core', 'fhmm_ros.library', 'fhmm_ros.mocap')):
            assert not any(d.startswith(('fhmm_ros.training', 'fhmm_ros.tools',
                                         'fhmm_ros.experiments')) for d in deps), name
        if name.startswith(('fhmm_ros.training', 'fhmm_ros.experiments')):
            assert not any(d.startswith(('fhmm_ros.tools', 'fhmm_ros.nodes'))
                           for d in deps), name


def private_reads(tree):
    """Return 'x._name' for every attribute read of a private name on something not self/cls."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith('_') and \
                not node.attr.startswith('__'):
            if isinstance(node.value, ast.Name) and node.value.id in ('self', 'cls'):
                continue
            found.append(ast.unparse(node))
    return found


def test_the_private_read_check_sees_one():
    tree = ast.parse('def f(model, self):\n    self._a = model._b\n    return model.__len__()')
    assert private_reads(tree) == ['model._b']


def test_no_module_reads_private_names_of_another_object():
    reads = {(name, r) for name, tree in modules().items() for r in private_reads(tree)}
    assert reads - ALLOWED_PRIVATE == set()
