"""evaluate_hybrid runs the leave-one-actor-out protocol on HDM05 and writes its tables."""
import json

from fhmm_ros.experiments import hybrid_protocol, hybrid_report
from fhmm_ros.tools import evaluate_hybrid
import pytest


@pytest.mark.slow
def test_evaluate_hybrid_writes_tables_between_its_markers(hdm05_root, tmp_path):
    out = tmp_path / 'hybrid.md'
    out.write_text('# Title\n\nkept\n\n' + hybrid_report.BEGIN + '\nSTALE TABLE\n' +
                   hybrid_report.END + '\n\nalso kept\n', encoding='utf-8')
    rc = evaluate_hybrid.main([str(hdm05_root), '--labels', 'squat1Reps', 'hopBothLegs1hops',
                               '--actors', 'dg', '--iterations', '2', '--hmm', 'hmm:5',
                               '--fhmm', 'fhmm:2x5', '--candidates', 'hmm:3', '--repeats', '1',
                               '--timed-frames', '30', '--select-iterations', '2',
                               '--min-covar', '0.03', '--compare-floors', '0.1', '--out',
                               str(out), '--json', str(tmp_path / 'r.json')])
    assert rc == 0
    text = out.read_text(encoding='utf-8')
    assert text.startswith('# Title\n\nkept\n') and text.rstrip().endswith('also kept')
    assert 'STALE TABLE' not in text and text.count(hybrid_report.BEGIN) == 1
    assert '| 0.03 | hybrid |' in text and 'chosen by BIC' in text
    assert '| 0.1 |' in text                   # the floor comparison's row
    assert '| 8 | dg (' in text                 # cost scaling of the fold, with its FHMM count
    results = json.loads((tmp_path / 'r.json').read_text())
    fold = results['folds'][0]
    assert fold['actor'] == 'dg' and fold['test_takes'] == 9 + 12
    assert all(0 <= fold['libraries'][n]['accuracy'] <= 1 for n in hybrid_protocol.LIBRARIES)
    assert fold['libraries']['all-HMM']['n_params'] < fold['libraries']['all-FHMM']['n_params']


def test_actor_is_read_from_hdm05_take_names():
    assert hybrid_protocol.actor_of('HDM_bk_squat1Reps_003_120.amc') == 'bk'
    assert hybrid_protocol.actor_of('mine.amc') is None
