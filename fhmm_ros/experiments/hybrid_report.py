"""
The hybrid-library evaluation as Markdown: a generated section between markers in a file.

The rest of the file (e.g. the discussion) is kept when the section is rewritten.
"""
import pathlib

from fhmm_ros.experiments.hybrid_protocol import floor_name, LIBRARIES, pct
from fhmm_ros.training.fit import spec_name
import numpy as np

BEGIN = '<!-- BEGIN evaluate_hybrid: generated, do not edit by hand -->'
END = '<!-- END evaluate_hybrid -->'


def summary(results, min_covar):
    """Return the totals over the folds of one variance floor, for each library."""
    folds = [f for f in results['folds'] if f['min_covar'] == min_covar]
    out = {}
    for name in LIBRARIES:
        libs = [f['libraries'][name] for f in folds]
        correct = sum(x['correct'] for x in libs)
        takes = sum(f['test_takes'] for f in folds)
        out[name] = {
            'accuracy': correct / takes, 'correct': correct, 'takes': takes,
            'n_params': float(np.mean([x['n_params'] for x in libs])),
            'n_fhmm': float(np.mean([x['n_fhmm'] for x in libs])),
            'us_window': float(np.mean([x['us_per_frame_window'] for x in libs])),
            'us_segment': float(np.mean([x['us_per_frame_segment'] for x in libs])),
            'window_accuracy': float(np.mean([x['window_frame_accuracy'] for x in libs])),
            'errors_to_fhmm': sum(x['errors_to_fhmm'] for x in libs),
            'errors': sum(len(x['errors']) for x in libs),
        }
    return out


def markdown(results):
    """Return the generated section: settings, main table, per-fold detail, selection."""
    s = results['settings']
    floors = s['min_covar']
    main = floors[-1]
    lines = [BEGIN, '',
             f'Command: `{results["command"]}`  ',
             f'Seed {s["seed"]}, {s["iterations"]} EM iterations per model (exactly; no '
             f'tolerance), HMM {spec_name(s["hmm"])} and FHMM '
             f'{spec_name(s["fhmm"])} left-to-right, distances from '
             f'{s["distance_samples"]} sampled sequences per model, recognizer window '
             f'{s["window_s"]} s with {s["n_filters"]} filters, cost timed on '
             f'{s["timed_frames"]} frames, best of {s["repeats"]}; source '
             f'{results["source"]}; runtime {results["seconds"] / 60:.1f} min with --jobs '
             f'{s["jobs"]} on this machine (2 cores, shared with other work).', '',
             '### Leave one actor out: accuracy, size, cost', '',
             '| variance floor (rad²) | library | FHMMs (mean of folds) | take accuracy | '
             'parameters | µs/frame window | µs/frame segment | window frame accuracy | '
             'cost vs all-FHMM |',
             '|---|---|---|---|---|---|---|---|---|']
    for floor in floors:
        tot = summary(results, floor)
        base = tot['all-FHMM']
        for name in LIBRARIES:
            t = tot[name]
            lines.append(f'| {floor_name(floor)} | {name} | {t["n_fhmm"]:.1f} of '
                         f'{len(results["labels"])} | '
                         f'{pct(t["accuracy"])} ({t["correct"]}/{t["takes"]}) | '
                         f'{t["n_params"]:,.0f} | {t["us_window"]:.0f} | '
                         f'{t["us_segment"]:.0f} | {pct(t["window_accuracy"])} | '
                         f'{t["us_window"] / base["us_window"]:.2f}x |')
    compared = results.get('floor_comparison')
    if compared:
        main_tot = {x: summary(results, x) for x in floors}
        lines += ['', 'Variance floor against model family (all-HMM and all-FHMM only, same '
                  'folds, shapes, iterations and seed):', '',
                  '| variance floor (rad²) | all-HMM | all-FHMM | wrong answers went most to |',
                  '|---|---|---|---|']
        rows = [(r['min_covar'], r['all-HMM'], r['all-FHMM'],
                 r['all-HMM']['wrong_answers'], r['all-FHMM']['wrong_answers'])
                for r in compared]
        for x, t in main_tot.items():
            rows.append((x, t['all-HMM'], t['all-FHMM'], None, None))
        for x, h, f, wh, wf in sorted(rows, key=lambda r: 1e-3 if r[0] is None else r[0]):
            if wh is None:
                where = 'see the per-class table below'
            else:
                where = '; '.join(
                    f'{n}: ' + ', '.join(f'{k} {v}' for k, v in list(w.items())[:2])
                    for n, w in (('HMM', wh), ('FHMM', wf)))
            lines.append(f'| {floor_name(x)} | {pct(h["accuracy"])} | {pct(f["accuracy"])} | '
                         f'{where} |')
    scaled = [f for f in results['folds'] if 'cost_scaling' in f]
    if scaled:
        lines += ['', f'Cost against library size (window mode, µs/frame; floor '
                  f'{floor_name(scaled[0]["min_covar"])}; every model of the fold repeated n '
                  'times, as a library with n times the classes would cost; the hybrid '
                  'column holds the choice of FHMMs made in that fold):', '',
                  '| models | fold: test actor (hybrid FHMMs) | ' + ' | '.join(LIBRARIES) +
                  ' | hybrid / all-FHMM |',
                  '|---|---|' + '---|' * (len(LIBRARIES) + 1)]
        for fold in scaled:
            n_fhmm = fold['libraries']['hybrid']['n_fhmm']
            for factor, c in fold['cost_scaling'].items():
                lines.append(f'| {int(factor) * len(results["labels"])} | {fold["actor"]} '
                             f'({int(factor) * n_fhmm} of {int(factor) * len(results["labels"])}'
                             ') | ' + ' | '.join(f'{c[n]:.0f}' for n in LIBRARIES) +
                             f' | {c["hybrid"] / c["all-FHMM"]:.2f} |')
    lines += ['', 'Take accuracy: every take of the test actor, whole-take argmax of the '
              'log-likelihood per frame. Window frame accuracy: the test takes played back to '
              'back in a seeded order, each frame counted correct when the window-mode winner '
              'is the class being played (frames near the start of a take still see the '
              'previous one, so this is lower than take accuracy for every library).', '',
              f'### Per fold (variance floor {floor_name(main)})', '',
              '| test actor | train / test takes | threshold (nats/frame) | classes with FHMMs | '
              'all-HMM | all-FHMM | hybrid | best k on the test actor |',
              '|---|---|---|---|---|---|---|---|']
    folds = [f for f in results['folds'] if f['min_covar'] == main]
    for f in folds:
        fh = sorted(x for x, c in f['choice'].items() if c == 'fhmm')
        acc = {n: f['libraries'][n]['accuracy'] for n in LIBRARIES}
        best = max(r['accuracy'] for r in f['test_sweep'])
        ks = [str(r['n_fhmm']) for r in f['test_sweep'] if r['accuracy'] == best]
        lines.append(f'| {f["actor"]} | {f["train_takes"]} / {f["test_takes"]} | '
                     f'{f["threshold"]:.3g} | {", ".join(fh) or "none"} | '
                     f'{pct(acc["all-HMM"])} | {pct(acc["all-FHMM"])} | '
                     f'{pct(acc["hybrid"])} | k = {", ".join(ks)} ({pct(best)}) |')
    lines += ['', 'Held-out sweep (chosen on the two training actors, one left out at a time) '
              'and the same sweep on the test actor, accuracy for k = classes given FHMMs '
              'in order of nearest-neighbour distance:', '']
    for f in folds:
        held = ', '.join(f'{r["n_fhmm"]}: {pct(r["accuracy"])}' for r in f['heldout_sweep'])
        tested = ', '.join(f'{r["n_fhmm"]}: {pct(r["accuracy"])}' for r in f['test_sweep'])
        lines += [f'- test {f["actor"]}: held-out {held}', f'  test {tested}']
    lines += ['', f'### Per class (correct takes over the folds, floor {floor_name(main)}) and '
              'nearest neighbours',
              '', '| class | takes | all-HMM | all-FHMM | hybrid | FHMM in folds | '
              'nearest neighbour in the HMM space (distance, per fold) |',
              '|---|---|---|---|---|---|---|']
    for x in results['labels']:
        takes = sum(f['libraries']['hybrid']['per_class_takes'][x] for f in folds)
        row = [sum(f['libraries'][n]['per_class_correct'][x] for f in folds) for n in LIBRARIES]
        n_fhmm = sum(f['choice'][x] == 'fhmm' for f in folds)
        near = '; '.join(f'{f["nearest"][x][0]} ({f["nearest"][x][1]:.3g})' for f in folds)
        lines.append(f'| {x} | {takes} | {row[0]} | {row[1]} | {row[2]} | {n_fhmm} of '
                     f'{len(folds)} | {near} |')
    lines.append('')
    for floor in floors:
        tot = summary(results, floor)
        attract = {}
        for f in results['folds']:
            if f['min_covar'] == floor:
                for name in LIBRARIES:
                    for _, p, _ in f['libraries'][name]['errors']:
                        attract.setdefault(name, {}).setdefault(p, 0)
                        attract[name][p] += 1
        top = '; '.join(f'{name}: ' + ', '.join(
            f'{p} {c}' for p, c in sorted(attract.get(name, {}).items(),
                                          key=lambda pc: -pc[1])[:2]) for name in LIBRARIES)
        h = tot['hybrid']
        lines.append(f'- floor {floor_name(floor)}: classes that wrong answers went to most '
                     f'({top}); hybrid errors to a class modelled by an FHMM: '
                     f'{h["errors_to_fhmm"]} of {h["errors"]} (FHMMs: {h["n_fhmm"]:.1f} of '
                     f'{len(results["labels"])} models).')
    lines.append('')
    sel = results.get('selection')
    if sel:
        cs = results['settings']['selection']
        lines += ['### Model order per class: BIC and held-out likelihood', '',
                  f'All takes of each class (takes shorter than the largest candidate skipped), '
                  f'candidates `{cs["candidates"]}`, variance floor '
                  f'{floor_name(cs["min_covar"])}, '
                  f'{cs["iterations"]} EM iterations, {cs["restarts"]} initialisation(s) per '
                  f'fit, held-out: {cs["folds"]}-fold cross-validation over takes '
                  '(log-likelihood per frame of the left-out takes). BIC = -2 log L + '
                  'p ln(frames), lower is better.', '',
                  '| class | chosen by BIC | chosen held-out | ' +
                  ' | '.join(r['candidate'] for r in next(iter(sel.values()))['table']) + ' |',
                  '|---|---|---|' + '---|' * len(next(iter(sel.values()))['table'])]
        for x, rec in sel.items():
            cells = []
            for r in rec['table']:
                if 'error' in r:
                    cells.append('failed')
                else:
                    cells.append(f'{r["bic"]:.4g} / {r["heldout_ll_per_frame"]:.2f}')
            lines.append(f'| {x} | {rec["chosen_by_bic"]} | {rec["chosen"]} | '
                         + ' | '.join(cells) + ' |')
        lines += ['', 'Cells: BIC / held-out log-likelihood per frame (nats).', '']
    lines.append(END)
    return '\n'.join(lines) + '\n'


def write_section(path, section):
    """Replace the generated section of a Markdown file (or create the file with it)."""
    path = pathlib.Path(path)
    text = path.read_text(encoding='utf-8') if path.exists() else ''
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        tail = rest.split(END, 1)[1]
        text = head + section.rstrip('\n') + tail
    else:
        text = text + ('\n' if text and not text.endswith('\n') else '') + section
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding='utf-8')
