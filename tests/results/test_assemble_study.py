"""scripts/results/assemble_study.py on synthetic run folders: the cut keeps exactly what lies at
or before the common end time, a run that ends early and two runs of one seed at one velocity
are refused. `compare` is replaced by /bin/true here: what is tested is the cut, not compare."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "results", "assemble_study.py")
STUB = "/bin/true"


def make_run(folder, velocity, seed, t_end, dt_row=1e-4, bond_N=2.76e-7):
    os.makedirs(os.path.join(folder, "psd"))
    os.makedirs(os.path.join(folder, "fluid"))
    with open(os.path.join(folder, "scene.txt"), "w") as f:
        f.write(f"primary_count = 5000\nbulk_velocity_m_per_s = {velocity}\n")
    with open(os.path.join(folder, "case_resolved.nml"), "w") as f:
        f.write(f"&particles\n  seed = {seed}     ! [-] seed\n/\n&fragmentation\n  bond_strength_N = {bond_N!r}  ! [N]\n/\n")
    n = int(round(t_end / dt_row))
    with open(os.path.join(folder, "timeseries.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "floc_count", "wall_time_s"])
        for k in range(n + 1):
            w.writerow([f"{k * dt_row:.6g}", 5000 - k, f"{2.0 * k:.3f}"])
    with open(os.path.join(folder, "floc_events.csv"), "w") as f:
        f.write("time_s,event,size_i,size_j,fragment_i,fragment_j,outcome\n")
        for t in (1e-5, 4e-4, 1e-3, 1.0000001e-3, 1.7e-3):
            if t <= t_end:
                f.write(f"{t!r},1,1,1,0,0,1\n")
    for k, t in enumerate((0.0, 5e-4, 1e-3, 1.5e-3)):
        if t <= t_end:
            with open(os.path.join(folder, "psd", f"psd_{k:06d}.csv"), "w") as f:
                f.write(f"# time_s = {t!r}\nfloc_id,primaries,radius_m,radius_over_Rp\n0,1,5e-7,1\n")
    with open(os.path.join(folder, "fluid.pvd"), "w") as f:
        f.write("<VTKFile><Collection>\n")
        for k, t in enumerate((0.0, 1e-3, 2e-3)):
            if t <= t_end:
                open(os.path.join(folder, "fluid", f"fluid_{k:06d}.vtr"), "w").close()
                f.write(f'<DataSet timestep="{t!r}" group="" part="0" file="fluid/fluid_{k:06d}.vtr"/>\n')
        f.write("</Collection></VTKFile>\n")


def assemble(out, end, runs, row=None):
    args = ["--row", row] if row else ["--end-time", str(end)]
    return subprocess.run([sys.executable, SCRIPT, "--out", out, "--binary", STUB] + args + runs,
                          capture_output=True, text=True)


class AssembleStudy(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_the_cut_keeps_what_lies_at_or_before_the_end_time(self):
        a, b = os.path.join(self.d, "a"), os.path.join(self.d, "b")
        make_run(a, 0.75, 11, 2e-3)
        make_run(b, 1.0, 11, 1.2e-3)  # the same seed at another velocity: a second member
        r = assemble(os.path.join(self.d, "study"), 1e-3, [a, b])
        self.assertEqual(r.returncode, 0, r.stderr)
        m = os.path.join(self.d, "study", "members", "u075_a")
        with open(os.path.join(m, "timeseries.csv")) as f:
            rows = list(csv.reader(f))[1:]
        self.assertEqual(len(rows), 11)
        self.assertEqual(float(rows[-1][0]), 1e-3)
        with open(os.path.join(m, "floc_events.csv")) as f:
            times = [float(ln.split(",")[0]) for ln in list(f)[1:]]
        self.assertEqual(times, [1e-5, 4e-4, 1e-3])  # 1.0000001e-3 lies past the end
        self.assertEqual(sorted(os.listdir(os.path.join(m, "psd"))), ["psd_000000.csv", "psd_000001.csv", "psd_000002.csv"])
        self.assertEqual(sorted(os.listdir(os.path.join(m, "fluid"))), ["fluid_000000.vtr", "fluid_000001.vtr"])
        with open(os.path.join(m, "manifest.json")) as f:
            self.assertIn('"wall_time_s": 20.0', f.read())  # the wall time at the cut, not at the run's end
        with open(os.path.join(self.d, "study", "ensembles", "base", "members.tsv")) as f:
            lines = [ln.rstrip("\n").split("\t") for ln in f][1:]
        self.assertEqual([(ln[1], ln[4]) for ln in lines], [("0", "completed"), ("1", "completed")])

    def test_a_run_that_ends_before_the_end_time_is_refused(self):
        a = os.path.join(self.d, "a")
        make_run(a, 0.75, 11, 7e-4)
        r = assemble(os.path.join(self.d, "study"), 1e-3, [a])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("before the common end time", r.stderr)

    def test_one_seed_at_one_velocity_twice_is_refused(self):
        a, b = os.path.join(self.d, "a"), os.path.join(self.d, "b")
        make_run(a, 0.75, 11, 2e-3)
        make_run(b, 0.75, 11, 2e-3)
        r = assemble(os.path.join(self.d, "study"), 1e-3, [a, b])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("same seed", r.stderr)

    def test_a_row_joins_the_study_at_its_end_time(self):
        a, b, c = (os.path.join(self.d, x) for x in "abc")
        make_run(a, 0.75, 11, 2e-3)
        make_run(b, 0.75, 11, 2e-3, bond_N=8.28e-8)  # the base's seed: another row may repeat it
        make_run(c, 0.75, 12, 1.5e-3)
        study = os.path.join(self.d, "study")
        self.assertEqual(assemble(study, 1e-3, [a]).returncode, 0)
        r = assemble(study, None, [b], row="bond_0.3x")
        self.assertEqual(r.returncode, 0, r.stderr)
        m = os.path.join(study, "members", "bond_0.3x_u075_b")
        with open(os.path.join(m, "timeseries.csv")) as f:
            self.assertEqual(float(list(csv.reader(f))[-1][0]), 1e-3)  # the study's end time
        self.assertTrue(os.path.exists(os.path.join(study, "ensembles", "bond_0.3x", "members.tsv")))
        with open(os.path.join(study, "ensembles", "bond_0.3x", "row.txt")) as f:
            self.assertEqual(f.read().strip(), "sets=fragmentation.bond_strength_N=8.28e-08")
        again = assemble(study, None, [c], row="bond_0.3x")
        self.assertNotEqual(again.returncode, 0)
        self.assertIn("already has a row", again.stderr)
        unknown = assemble(study, None, [c], row="bond_7x")
        self.assertNotEqual(unknown.returncode, 0)
        self.assertIn("not a row of", unknown.stderr)


if __name__ == "__main__":
    unittest.main()
