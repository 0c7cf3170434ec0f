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
A second seed at the finest dt_f (--seeds 2) gives the scale of the seed-to-seed scatter."""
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
    a = ap.parse_args()
    base = open(a.base).read()
    u_bulk = float(re.search(r'bulk_velocity_m_per_s\s*=\s*([-+0-9.eE]+)', base).group(1))
    dts = [float(x) for x in a.dts.split(',')]
    runs = [(dt, 1) for dt in dts] + [(dts[0], s) for s in range(2, a.seeds + 1)]
    os.makedirs(a.out, exist_ok=True)
    results = []
    for dt, seed in runs:
        name = 'wp_dt%.0e_seed%d' % (dt, seed) + ('_macro%.0e' % a.macro_step if a.macro_step > 0 else '')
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


if __name__ == '__main__':
    main()
