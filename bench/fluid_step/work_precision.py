#!/usr/bin/env python3
"""Work-precision of the fluid time step in the coupled paper scene (issue 9, docs/performance_flow.md).

For each dt_f the base case is rewritten with &coupling fluid_time_step_s = &particles macro_step_s =
dt_f (multi-rate DEM), output intervals that are multiples of every dt_f (no output cuts a fluid step),
and run to the same end time from the same seed. Each run is compared with the finest dt_f:
  fluid field: max and rms over the cells of |u - u_ref| / U_bulk and |v - v_ref| / U_bulk (cell-centred
               u, v of the last fluid snapshot, VTK), and the driving gradient G;
  flocs:       mean primaries per floc, collision attempts, bonds, kinetic energy (timeseries.csv, last row);
  cost:        wall time of the run (timeseries.csv wall_time_s) and the mean fluid outer iterations.
Usage (from the worktree):
  python3 bench/fluid_step/work_precision.py [--base CASE] [--end 2e-5] [--dts 1e-7,2e-7,5e-7,1e-6,2e-6]
         [--seeds 1] [--out /tmp/fluid_step_wp] [--bin build/bin/asphaltene-floc] [--macro-step S]
         [--all-seeds] [--set GROUP:KEY=VALUE ...] [--tag NAME] [--ref-tag NAME]
A second seed at the finest dt_f (--seeds 2) gives the scale of the seed-to-seed scatter.
--all-seeds runs every dt_f at every seed and prints the bonds' paired change against the first dt_f
(same seed) with its standard error. --set overrides (or adds) a key of the base case, e.g.
--set coupling:mode="'one_way'" or --set coupling:exchange="'semi_implicit'"; --tag names those runs, and
--ref-tag takes the paired reference (first dt_f, or --ref-dt) from the runs of another tag in the same --out."""
import argparse, csv, glob, math, os, re, subprocess, sys


def rewrite(text, dt, end, seed, name, macro):
    def sub(key, value, t):
        t2, n = re.subn(r'(\b%s\s*=\s*)[-+0-9.eEdD]+' % key, r'\g<1>%s' % value, t)
        if n == 0:
            sys.exit('base case has no key %s' % key)
        return t2
    t = sub('macro_step_s', repr(macro if macro > 0 else dt), text)
    t = sub('fluid_time_step_s', repr(dt), t)
    t = sub('end_time_s', repr(end), t)
    t = sub('seed', str(seed), t)
    t = sub('timeseries_interval_s', repr(end / 10), t)
    t = sub('snapshot_interval_s', repr(end), t)
    t = sub('psd_interval_s', repr(end), t)
    t = re.sub(r"(&checkpoint\s*\n\s*interval_s\s*=\s*)[-+0-9.eEdD]+", r'\g<1>%r' % end, t)
    t = re.sub(r"(\bname\s*=\s*)'[^']*'", r"\g<1>'%s'" % name, t)
    return t


def set_key(text, group, key, value):
    """Replace key = value inside &group (or add the line right after '&group')."""
    m = re.search(r'&%s\b[^\n]*\n(.*?)^/' % group, text, re.S | re.M)
    if not m:
        sys.exit('base case has no group &%s' % group)
    body = m.group(1)
    body2, n = re.subn(r"(\b%s\s*=\s*)('[^']*'|[-+0-9.eEdD]+)" % key, lambda mm: mm.group(1) + value, body)
    if n == 0:
        body2 = '  %s = %s\n' % (key, value) + body
    return text[:m.start(1)] + body2 + text[m.end(1):]


def read_vtr(path):
    text = open(path).read()
    out = {}
    for m in re.finditer(r'<DataArray[^>]*Name="(\w+)"[^>]*>([^<]*)</DataArray>', text):
        out[m.group(1)] = [float(x) for x in m.group(2).split()]
    return out


def last_row(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows, rows[-1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--base', default='bench/fluid_step/paper_u075_multirate_dtf.nml')
    ap.add_argument('--end', type=float, default=2e-5)
    ap.add_argument('--dts', default='1e-7,2e-7,5e-7,1e-6,2e-6')
    ap.add_argument('--seeds', type=int, default=1)
    ap.add_argument('--out', default='/tmp/fluid_step_wp')
    ap.add_argument('--bin', default='build/bin/asphaltene-floc')
    ap.add_argument('--macro-step', type=float, default=0,
                    help='hold &particles macro_step_s at this value (s) instead of dt_f: separates the '
                         'fluid step from the DEM macro step')
    ap.add_argument('--reuse', action='store_true', help='do not rerun cases whose output exists')
    ap.add_argument('--all-seeds', action='store_true', help='every dt_f at every seed; paired bond changes')
    ap.add_argument('--set', action='append', default=[], help='GROUP:KEY=VALUE override of the base case')
    ap.add_argument('--tag', default='', help='suffix of the run names (for runs with --set)')
    ap.add_argument('--ref-tag', default=None, help='tag of the paired reference runs (default: --tag)')
    ap.add_argument('--ref-dt', type=float, default=0, help='dt_f of the paired reference (default: the first)')
    a = ap.parse_args()
    base = open(a.base).read()
    for s in a.set:
        gk, value = s.split('=', 1)
        group, key = gk.split(':')
        base = set_key(base, group, key, value)
    u_bulk = float(re.search(r'bulk_velocity_m_per_s\s*=\s*([-+0-9.eE]+)', base).group(1))
    dts = [float(x) for x in a.dts.split(',')]
    if a.all_seeds:
        runs = [(dt, s) for dt in dts for s in range(1, a.seeds + 1)]
    else:
        runs = [(dt, 1) for dt in dts] + [(dts[0], s) for s in range(2, a.seeds + 1)]
    os.makedirs(a.out, exist_ok=True)
    results = []

    def run_name(dt, seed, tag):
        return ('wp_dt%.0e_seed%d' % (dt, seed) + ('_macro%.0e' % a.macro_step if a.macro_step > 0 else '')
                + ('_end%.0e' % a.end if a.end != 2e-5 else '') + ('_' + tag if tag else ''))

    for dt, seed in runs:
        name = run_name(dt, seed, a.tag)
        case = os.path.join(a.out, name + '.nml')
        folder = os.path.join(a.out, name)
        if not (a.reuse and glob.glob(os.path.join(folder, '*', 'timeseries.csv'))):
            open(case, 'w').write(rewrite(base, dt, a.end, seed, name, a.macro_step))
            subprocess.run([a.bin, 'run', case, '--out', folder, '--end-time', repr(a.end)], check=True,
                           stdout=subprocess.DEVNULL)
        ts = glob.glob(os.path.join(folder, '*', 'timeseries.csv'))[0]
        rows, last = last_row(ts)
        vtr = sorted(glob.glob(os.path.join(os.path.dirname(ts), 'fluid', '*.vtr')))[-1]
        f = read_vtr(vtr)
        outer = [float(r['fluid_outer_iterations']) for r in rows[1:]]
        results.append(dict(dt=dt, seed=seed, last=last, field=f, outer=sum(outer) / max(len(outer), 1)))
    ref = results[0]
    cols = ['dt_f (s)', 'seed', 'max|du|/U', 'rms|du|/U', 'max|dv|/U', 'G (N/m3)', 'mean prim/floc',
            'attempts', 'bonds', 'E_kin (J)', 'outer/step', 'wall (s)']
    print('| ' + ' | '.join(cols) + ' |')
    print('|' + '---|' * len(cols))
    for r in results:
        du = [abs(x - y) / u_bulk for x, y in zip(r['field']['u'], ref['field']['u'])]
        dv = [abs(x - y) / u_bulk for x, y in zip(r['field']['v'], ref['field']['v'])]
        l = r['last']
        print('| %.0e | %d | %.2e | %.2e | %.2e | %.4g | %.4f | %s | %s | %.4e | %.2f | %.1f |' % (
            r['dt'], r['seed'], max(du), math.sqrt(sum(x * x for x in du) / len(du)), max(dv),
            float(l['pressure_gradient_N_per_m3']), float(l['mean_primaries_per_floc']),
            l['collision_attempts'], l['bonds'], float(l['kinetic_energy_J']), r['outer'],
            float(l['wall_time_s'])))
    if not a.all_seeds:
        return
    ref_tag = a.tag if a.ref_tag is None else a.ref_tag
    ref_dt = a.ref_dt if a.ref_dt > 0 else dts[0]
    ref_bonds = {}
    for s in range(1, a.seeds + 1):
        ts = glob.glob(os.path.join(a.out, run_name(ref_dt, s, ref_tag), '*', 'timeseries.csv'))
        if not ts:
            sys.exit('no reference run for seed %d (tag %r)' % (s, ref_tag))
        ref_bonds[s] = float(last_row(ts[0])[1]['bonds'])
    print()
    print('| dt_f | bonds (per seed) | mean | paired change vs %.0e s%s (s.e.) | attempts | wall (s) |'
          % (ref_dt, ' ' + ref_tag if ref_tag else ''))
    print('|---|---|---|---|---|---|')
    for dt in dts:
        rs = [r for r in results if r['dt'] == dt]
        b = [float(r['last']['bonds']) for r in rs]
        d = [x - ref_bonds[r['seed']] for x, r in zip(b, rs)]
        n = len(d)
        mean_d = sum(d) / n
        se = math.sqrt(sum((x - mean_d) ** 2 for x in d) / (n - 1) / n) if n > 1 else float('nan')
        ref_mean = sum(ref_bonds[r['seed']] for r in rs) / n
        att = sum(float(r['last']['collision_attempts']) for r in rs) / n
        wall = sum(float(r['last']['wall_time_s']) for r in rs) / n
        print('| %.0e s | %s | %.2f | %+.2f +- %.2f (%+.0f %%) | %.1f | %.1f |' % (
            dt, ', '.join('%d' % x for x in b), sum(b) / n, mean_d, se, 100 * mean_d / ref_mean, att, wall))


if __name__ == '__main__':
    main()
