#!/usr/bin/python3
"""The die case with EEPA in LAMMPS (pair_style tamp, fix tamp/wall) against tamp's own engine.

tamp fills a small die ballistically and lets it settle; the bed becomes a packing file (a LAMMPS data file); a press
case starts from it, and runs in tamp and, through `tamp export-lammps`, in LAMMPS on 1 and 2 MPI
ranks. The upper punch's force against its position must agree between the engines, and between
1 and 2 ranks, within 2 % of the peak force or within twice the scatter of tamp itself,
whichever is larger. The scatter is the largest difference between tamp's run and three tamp runs
whose time steps differ from it by a few parts in 1e9. A bed of 700 spheres rearranging under the punch is chaotic: rounding-level
differences (summation order, a time step's last digit) grow to several per cent of the force by
the end of the press, in either engine. A wrong law, wall or history gives far more than that.

usage: test_die_press.py TAMP TAMP_LAMMPS WORK_DIR
"""
import csv
import os
import pathlib
import shutil
import subprocess
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

TOLERANCE = 0.02  # of the peak punch force

CASE = """[simulation]
seed = 7
time_step = "auto"
[materials.powder]
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.3
[materials.steel]
density = 7850.0
youngs_modulus = 2.1e11
poisson_ratio = 0.3
[[contacts]]
pair = ["powder", "powder"]
normal = "eepa"
restitution = 0.5
friction = 0.5
rolling_friction = 0.01
eepa = {{ slope_exponent = 1.5, tensile_exponent = 1.5, plasticity_ratio = 0.5, pull_off_force = "-5 uN", surface_energy = "0.05 J/m2", tangential_stiffness_multiplier = 0.2857 }}
[[contacts]]
pair = ["powder", "steel"]
normal = "hertz_mindlin"
restitution = 0.5
friction = 0.3
rolling_friction = 0.01
[die]
radius = "4 mm"
height = "30 mm"
material = "steel"
{rest}
"""
FILL = """[powder]
material = "powder"
diameter = "1 mm"
count = 700
[[process]]
stage = "fill"
method = "ballistic"
[[process]]
stage = "settle"
until = { kinetic_to_potential = 1e-6 }
[output]
dir = "fill"
"""
PRESS = """[powder]
material = "powder"
packing_file = "packing.data"
[[process]]
stage = "press"
velocity = "50 mm/s"
target_position = "{target} m"
[output]
dir = "press"
every = "50 us"
"""


def run(cmd, cwd, env=None):
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, cmd))} exited {r.returncode}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def write_packing(vtp, path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(vtp))
    reader.Update()
    data = reader.GetOutput()
    x = vtk_to_numpy(data.GetPoints().GetData())
    radius = vtk_to_numpy(data.GetPointData().GetArray("radius"))
    ids = vtk_to_numpy(data.GetPointData().GetArray("id"))
    top = float((x[:, 2] + radius).max())
    with open(path, "w") as f:
        f.write(f"ballistic fill by tamp: {len(ids)} spheres\n\n{len(ids)} atoms\n1 atom types\n\n"
                f"-0.005 0.005 xlo xhi\n-0.005 0.005 ylo yhi\n-0.001 0.031 zlo zhi\n\nAtoms\n\n")
        for i, p, r in zip(ids, x, radius):
            f.write(f"{int(i)} 1 {2 * r:.17g} 2500 {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
    return top


def curve(path, z_key, f_key):
    with open(path) as f:
        rows = [(float(r[z_key]), abs(float(r[f_key]))) for r in csv.DictReader(f)]
    return sorted(rows, key=lambda r: -r[0])  # from the start of the press, punch going down


def force_at(curve_rows, z):
    for (z0, f0), (z1, f1) in zip(curve_rows, curve_rows[1:]):
        if z1 <= z <= z0:
            return f0 + (f1 - f0) * (z - z0) / (z1 - z0) if z0 != z1 else f1
    return None


def compare(a, b):
    """Largest force difference of curve b from a, at a's points within b's range."""
    worst, peak = 0.0, max(f for _, f in a)
    for z, f in a:
        g = force_at(b, z)
        if g is not None:
            worst = max(worst, abs(g - f))
    return worst, peak


def main():
    tamp, tamp_lammps, work = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    (work / "fill.toml").write_text(CASE.format(rest=FILL))
    run([tamp, "run", "fill.toml", "--quiet", "--threads", "2"], work)
    last = sorted((work / "fill").glob("particles_*.vtp"))[-1]  # the settled bed
    top = write_packing(last, work / "packing.data")
    target = top - 2.0e-3  # 2 mm of punch travel into the bed (about 16 %)
    (work / "press.toml").write_text(CASE.format(rest=PRESS.format(target=f"{target:.9g}")))
    run([tamp, "run", "press.toml", "--quiet", "--threads", "2"], work)
    ref = curve(work / "press" / "timeseries.csv", "upper_punch_z_m", "upper_punch_force_N")
    deck = (work / "press_ref.lmp")
    run([tamp, "export-lammps", "press.toml", "--out", deck.name], work)
    dt = float(next(l.split()[1] for l in deck.read_text().splitlines() if l.startswith("timestep")))
    scatter = 0.0
    for k, eps in enumerate((1e-9, -1e-9, 3e-9)):
        run([tamp, "run", "press.toml", "--quiet", "--threads", "2", "--output", f"perturbed_{k}",
             "--set", f"simulation.time_step={dt * (1 + eps)!r}"], work)
        perturbed = curve(work / f"perturbed_{k}" / "timeseries.csv", "upper_punch_z_m",
                          "upper_punch_force_N")
        worst, peak = compare(ref, perturbed)
        scatter = max(scatter, worst)
    allowed = max(TOLERANCE * peak, 2.0 * scatter)
    print(f"tamp against tamp with the time step changed by -1e-9, 1e-9 and 3e-9: peak {peak:.5g} N, largest difference "
          f"{scatter:.4g} N ({100 * scatter / peak:.2f} % of the peak); allowed "
          f"{allowed:.4g} N ({100 * allowed / peak:.2f} %)")

    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    curves = {}
    for ranks in (1, 2):
        table = f"lammps_{ranks}.csv"
        run([tamp, "export-lammps", "press.toml", "--out", f"press_{ranks}.lmp", "--table", table], work)
        run(["mpirun", "-np", ranks, tamp_lammps, "-in", f"press_{ranks}.lmp", "-log",
             f"log_{ranks}.lammps", "-screen", "none"], work, env)
        curves[ranks] = curve(work / table, "upper_punch_z_m", "upper_punch_force_N")

    failures = []
    for ranks in (1, 2):
        worst, _ = compare(ref, curves[ranks])
        print(f"LAMMPS on {ranks} rank(s) against tamp: peak {peak:.5g} N, largest difference "
              f"{worst:.4g} N ({100 * worst / peak:.3f} % of the peak)")
        if not worst <= allowed:
            failures.append(f"{ranks} rank(s): {worst:.4g} N, more than the {allowed:.4g} N allowed")
    worst, _ = compare(curves[1], curves[2])
    print(f"LAMMPS 2 ranks against 1 rank: largest difference {worst:.4g} N ({100 * worst / peak:.3g} %)")
    if not worst <= allowed:
        failures.append(f"1 against 2 ranks: {worst:.4g} N")
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("OK: the EEPA die press agrees between LAMMPS + pair_style tamp (1 and 2 ranks) and tamp")


if __name__ == "__main__":
    main()
