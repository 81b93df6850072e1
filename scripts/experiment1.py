#!/usr/bin/python3
"""The thesis's Experiment 1 on virtual subjects: docs/studies/experiment1.md from one command.

Twelve subjects (six men, six women: ANSUR II records drawn among those in the thesis's ranges,
159-184 cm and 53-70 kg), each scanned twice (two scanner seeds of the same body). Three raters (one
expert, two naive) measure every scan twice: each places every landmark with an error of its
size (an isotropic Gaussian offset, put back on the skin along the surface normal), and
measure.standard takes Table 1 from those landmarks. The tape is the manual reference: the
expert's landmarks placed on the source body, measured there, plus a tape reading error. Then
the thesis's statistics (`soma stats reliability`: Pearson r, paired t, ICC, Cronbach's alpha)
for tape duplicates, digital duplicates, scan duplicates, between raters, and tape against
digital, written beside the thesis's own ranges.

  scripts/experiment1.py [--soma build/release/soma] [--work DIR] [--report docs/studies/experiment1.md]
  scripts/experiment1.py --subjects 4 --resolution 300      # a short run (ICCs need 3 subjects at least)
"""
import argparse, csv, json, math, os, subprocess, sys
import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Landmark placement error (SD of each coordinate, mm). Expert: within the 1-2 mm an experienced
# anthropometrist's repeated markings differ by (ISAK's TEM targets); naive: a few mm, as reported
# for untrained markers. Tape: the reading error of a tape (SD, mm).
RATERS = {'expert': 1.5, 'naive1': 4.0, 'naive2': 5.0}
TAPE_READING_MM = 1.0
# Weight, reported only, from the source body's volume: a whole-body density of 1.03 kg/l (between
# lean, 1.06-1.07, and obese, about 1.0).
WHOLE_BODY_DENSITY = 1.03
THESIS = {  # the thesis's ranges (its Results section)
    'tape duplicates': 'r 0.975-0.999, ICC 0.955-0.998',
    'digital duplicates': 'r 0.975-0.999, ICC 0.759-0.999, alpha 0.863-0.999',
    'tape against digital (expert)': 'ICC 0.855-0.995, alpha 0.959-0.999 (head circumference 0.446, wrist 0.678 and 0.654, bi-epicondylar humerus 0.695)',
}


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"experiment1: {' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}")
    return r.stdout


def read_ply(path):
    """Vertices (n x 3) and triangles of a binary little-endian PLY as our writer makes it."""
    with open(path, 'rb') as f:
        header, props, counts = [], {}, {}
        element = None
        while True:
            line = f.readline().decode().strip()
            header.append(line)
            if line.startswith('element'):
                _, element, n = line.split(); counts[element] = int(n); props[element] = []
            elif line.startswith('property') and 'list' not in line:
                props[element].append(line.split()[1:])
            if line == 'end_header':
                break
        types = {'float': '<f4', 'double': '<f8', 'int': '<i4', 'uint': '<u4', 'uchar': 'u1', 'short': '<i2'}
        vdt = np.dtype([(name, types[t]) for t, name in props['vertex']])
        v = np.frombuffer(f.read(vdt.itemsize * counts['vertex']), vdt)
        fdt = np.dtype([('n', 'u1'), ('i', '<i4', 3)])
        faces = np.frombuffer(f.read(fdt.itemsize * counts['face']), fdt)
    assert (faces['n'] == 3).all(), path
    return np.stack([v['x'], v['y'], v['z']], 1).astype(float), faces['i']


class Surface:
    def __init__(self, path):
        self.v, tri = read_ply(path)
        fn = np.cross(self.v[tri[:, 1]] - self.v[tri[:, 0]], self.v[tri[:, 2]] - self.v[tri[:, 0]])
        self.n = np.zeros_like(self.v)
        for k in range(3):
            np.add.at(self.n, tri[:, k], fn)
        self.n /= np.maximum(np.linalg.norm(self.n, axis=1, keepdims=True), 1e-12)
        self.tree = cKDTree(self.v)

    def onto(self, p):
        """p moved along the normal of its nearest vertex onto that vertex's tangent plane."""
        _, i = self.tree.query(p)
        return p - np.dot(p - self.v[i], self.n[i]) * self.n[i]


def write_landmarks(path, rows):
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['name', 'x [m]', 'y [m]', 'z [m]'])
        for name, p in rows:
            w.writerow([name] + [repr(float(c)) for c in p])


def read_landmarks(path):
    with open(path) as f:
        r = csv.DictReader(f)
        return [(row['name'], np.array([float(row['x [m]']), float(row['y [m]']), float(row['z [m]'])])) for row in r]


def volume_litres(path):
    v, tri = read_ply(path)
    return abs(np.einsum('ij,ij->i', v[tri[:, 0]], np.cross(v[tri[:, 1]], v[tri[:, 2]])).sum()) / 6 * 1e3


def placed(marks, surface, sd_mm, rng):
    return [(name, surface.onto(p + rng.normal(0, sd_mm * 1e-3, 3))) for name, p in marks]


def draw_cohort(population, n_per_sex, rng):
    """ANSUR II subjects (real records) in the thesis's ranges, 1.59-1.84 m and 53-70 kg, drawn at
    random; their stature and chest, waist and hip (buttock) circumferences are pinned on the
    sex's average virtual body, so that two scanner seeds scan the same body."""
    subjects = []
    for sex in ('female', 'male'):
        with open(os.path.join(population, f'ANSUR_II_{sex.upper()}_Public.csv'), encoding='latin-1') as f:
            rows = [r for r in csv.DictReader(f) if 1590 <= int(r['stature']) <= 1840 and 530 <= int(r['weightkg']) <= 700]
        for r in rng.choice(len(rows), n_per_sex, replace=False):
            r = rows[r]
            subjects.append({'id': f's{len(subjects) + 1:02d}', 'sex': sex, 'ansur_id': r['SubjectId'],
                             'stature': int(r['stature']) / 1e3, 'weight': int(r['weightkg']) / 10,
                             'chest': int(r['chestcircumference']) / 1e3, 'waist': int(r['waistcircumference']) / 1e3,
                             'hip': int(r['buttockcircumference']) / 1e3})
    return subjects


def scan_subject(soma, s, scan, work, resolution, cache):
    out = os.path.join(work, s['id'], f'scan{scan}')
    if not os.path.exists(os.path.join(out, 'validate_subject', 'named.landmarks.csv')):
        run([soma, 'run', os.path.join(HERE, 'pipelines/validate_subject.yaml'), '--quiet', '--cache', cache,
             '--results', out, '--set', f"preset={s['sex']}-average", f'seed={1000 * scan + int(s["id"][1:])}',
             f'resolution={resolution}', f"scan.stature={s['stature']}", f"scan.chest_girth={s['chest']}",
             f"scan.waist_girth={s['waist']}", f"scan.hip_girth={s['hip']}",
             '--target', 'scan.truth', '--target', 'scan.landmarks', '--target', 'body.segments',
             '--target', 'named.landmarks'])
    return os.path.join(out, 'validate_subject')


def measure_scan(soma, s, scan, folder, cache, rng):
    skin, source = Surface(os.path.join(folder, 'body.segments.ply')), Surface(os.path.join(folder, 'scan.truth.ply'))
    named, true = read_landmarks(os.path.join(folder, 'named.landmarks.csv')), read_landmarks(os.path.join(folder, 'scan.landmarks.csv'))
    for rater, sd in RATERS.items():
        for trial in (1, 2):
            write_landmarks(os.path.join(folder, f'{rater}_{trial}.csv'), placed(named, skin, sd, rng))
    for trial in (1, 2):
        write_landmarks(os.path.join(folder, f'tape_{trial}.csv'), placed(true, source, RATERS['expert'], rng))
    res = os.path.join(folder, 'measured')
    run([soma, 'run', os.path.join(HERE, 'pipelines/experiment1_measure.yaml'), '--quiet', '--cache', cache,
         '--results', res, '--set', f'dir={folder}', f"subject={s['id']}"])
    values = {}
    for name in [f'{r}_{t}' for r in RATERS for t in (1, 2)] + ['tape_1', 'tape_2']:
        with open(os.path.join(res, 'experiment1_measure', f'{name}.table.csv')) as f:
            row = next(csv.DictReader(f))
        values[name] = {k.split(' [')[0]: float(v) for k, v in row.items() if k != 'subject' and k.endswith('[mm]') and v}
        if name.startswith('tape'):  # the tape's reading error
            values[name] = {k: v + rng.normal(0, TAPE_READING_MM) for k, v in values[name].items()}
    return values


def reliability(soma, rows, name, work):
    """soma stats reliability --long on (subject, measurement, rater, trial, value) rows; per measurement summary."""
    path = os.path.join(work, 'stats', f'{name}.csv')
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['subject', 'measurement', 'rater', 'trial', 'value [mm]'])
        w.writerows(rows)
    out = os.path.join(work, 'stats', name)
    run([soma, 'stats', 'reliability', path, '--long', '--out', out])
    with open(os.path.join(out, 'reliability.csv')) as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text not in ('', 'NA', 'nan') else None


def ranges(summary, icc):
    """The comparison's row: ranges of r, ICC and alpha over the measurements, the lowest ICC's
    measurement, and how many paired t tests find a difference."""
    def col(key):
        return [(number(row[key]), row['measurement']) for row in summary if number(row.get(key, '')) is not None]
    def rng(vals):
        return f'{min(vals)[0]:.3f}-{max(vals)[0]:.3f}' if vals else 'n/a'
    r, i, a, t = col('r'), col(icc), col('alpha'), col('t_p')
    significant = sum(p < 0.05 for p, _ in t)
    lowest = min(i)[1] if i else ''
    return rng(r), rng(i), lowest, rng(a), (f'{significant} of {len(t)}' if t else 'n/a'), len(summary)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--soma', default=os.path.join(HERE, 'build/release/soma'))
    ap.add_argument('--work', default=os.path.join(os.environ.get('TMPDIR', '/tmp'), 'soma-experiment1'))
    ap.add_argument('--report', default=os.path.join(HERE, 'docs/studies/experiment1.md'))
    shared = os.environ.get('SOMA_SHARED_DATA', os.path.join(os.path.dirname(HERE), 'shared', 'data'))
    ap.add_argument('--population', default=os.path.join(shared, 'population'), help='the ANSUR II CSV files')
    ap.add_argument('--subjects', type=int, default=12, help='cohort size, half of each sex (default 12)')
    ap.add_argument('--resolution', type=int, default=520, help='scanner rows per head (default 520)')
    ap.add_argument('--seed', type=int, default=1, help='raters and tape errors (default 1)')
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    cache = os.path.join(a.work, 'cache')
    rng = np.random.default_rng(a.seed)
    cohort = draw_cohort(a.population, a.subjects // 2, np.random.default_rng(a.seed + 1000))
    data = {}  # (subject, scan) -> name -> measurement -> mm
    for s in cohort:
        for scan in (1, 2):
            folder = scan_subject(a.soma, s, scan, a.work, a.resolution, cache)
            s['volume_weight'] = volume_litres(os.path.join(folder, 'scan.truth.ply')) * WHOLE_BODY_DENSITY
            data[s['id'], scan] = measure_scan(a.soma, s, scan, folder, cache, rng)
            print(f"{s['id']} scan {scan}: measured", file=sys.stderr)
    def rows(pick):
        out = []
        for s in cohort:
            for method, trial, scan, name in pick:
                for m, v in data[s['id'], scan][name].items():
                    out.append([s['id'], m, method, trial, repr(v)])
        return out
    comparisons = [
        ('tape duplicates', 'tape_duplicates', [('tape', 1, 1, 'tape_1'), ('tape', 2, 1, 'tape_2')], 'ICC3'),
        *[(f'digital duplicates, {r}', f'digital_duplicates_{r}', [(r, 1, 1, f'{r}_1'), (r, 2, 1, f'{r}_2')], 'ICC3') for r in RATERS],
        ('scan duplicates (expert, trial 1)', 'scan_duplicates', [('scan1', 1, 1, 'expert_1'), ('scan2', 1, 2, 'expert_1')], 'ICC3'),
        ('between raters (trial 1)', 'between_raters', [(r, 1, 1, f'{r}_1') for r in RATERS], 'ICC3'),
        ('tape against digital (expert)', 'tape_vs_digital', [('tape', 1, 1, 'tape_1'), ('digital', 1, 1, 'expert_1')], 'ICC3'),
    ]
    lines = ['# Experiment 1 on virtual subjects: tape and digital anthropometry, duplicates and raters', '',
             f'Regenerate: `scripts/experiment1.py --subjects {a.subjects} --resolution {a.resolution} --seed {a.seed}`. '
             f'{len(cohort)} subjects ({sum(s["sex"] == "male" for s in cohort)} men): ANSUR II records drawn at random '
             f'among those in the thesis\'s ranges (statures {min(s["stature"] for s in cohort):.3f}-'
             f'{max(s["stature"] for s in cohort):.3f} m, weights {min(s["weight"] for s in cohort):.1f}-'
             f'{max(s["weight"] for s in cohort):.1f} kg; thesis 1.59-1.84 m, 53-70 kg), their stature, chest, waist and '
             'hip circumferences pinned on the sex\'s average virtual body, each scanned twice by the virtual scanner '
             '(two seeds, the same body). The virtual bodies weigh more than their records (source volume at '
             f'{WHOLE_BODY_DENSITY} kg/l: {min(s["volume_weight"] for s in cohort):.1f}-'
             f'{max(s["volume_weight"] for s in cohort):.1f} kg): the body model holds the girths, not the mass.', '',
             'Raters are landmark placement errors: an isotropic Gaussian offset of SD '
             + ', '.join(f'{sd} mm ({r})' for r, sd in RATERS.items())
             + ' on each named landmark, put back on the skin along the remesh\'s normal; measure.standard takes '
             'Table 1 from those landmarks. The tape is the manual reference: the expert\'s error on the true '
             f'landmarks of the source body, measured there, plus a reading error of SD {TAPE_READING_MM} mm. '
             'Statistics by `soma stats reliability --long` over the 28 measurements (ICC: Shrout-Fleiss (3,1), '
             'two-way mixed, consistency; t: paired, two-sided, p < 0.05 counted).', '',
             '| comparison | measurements | r | ICC(3,1) | lowest ICC | Cronbach\'s alpha | paired t, p < 0.05 | thesis |',
             '|---|---|---|---|---|---|---|---|']
    per = {}  # comparison -> measurement -> ICC(3,1)
    for title, name, pick, icc in comparisons:
        summary = reliability(a.soma, rows(pick), name, a.work)
        per[title] = {row['measurement']: number(row[icc]) for row in summary}
        r, i, low, al, t, n = ranges(summary, icc)
        thesis = next((v for k, v in THESIS.items() if title.startswith(k)), '')
        lines.append(f'| {title} | {n} | {r} | {i} | {low} | {al} | {t} | {thesis} |')
    lines += ['', '## ICC(3,1) per measurement', '',
              '| measurement | ' + ' | '.join(per) + ' |', '|---|' + '---|' * len(per)]
    for m in next(iter(per.values())):
        lines.append(f'| {m} | ' + ' | '.join('' if v.get(m) is None else f'{v[m]:.3f}' for v in per.values()) + ' |')
    # Where the ICC falls below the thesis's lowest, the between-subject spread is what it lacks.
    low = {m: v for m, v in per['tape against digital (expert)'].items() if v is not None and v < 0.855}
    spread = lambda m: np.std([data[s['id'], 1]['tape_1'][m] for s in cohort if m in data[s['id'], 1]['tape_1']], ddof=1)
    lines += ['', 'Below the thesis\'s lowest tape-against-digital ICC (0.855): '
              + (', '.join(f'{m} ({v:.3f}; between-subject SD {spread(m):.1f} mm)' for m, v in sorted(low.items())) or 'none')
              + '. An ICC is the share of the variance that lies between subjects: a measurement the virtual bodies '
              'barely vary by has a low ICC from the same landmark error that leaves a girth\'s ICC near 1.']
    lines += ['', 'Per-measurement tables: the `reliability.csv`, `icc.csv` and `pairs.csv` that `soma stats` wrote under '
              f'WORK/stats/ (here {os.path.basename(a.work)}/stats).', '']
    os.makedirs(os.path.dirname(a.report), exist_ok=True)
    open(a.report, 'w').write('\n'.join(lines))
    print('\n'.join(lines))


if __name__ == '__main__':
    main()
