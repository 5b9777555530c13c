#!/usr/bin/python3
"""The die case with EEPA in LAMMPS (pair_style tamp, fix tamp/wall) against tamp's own engine.

tamp fills a small die ballistically and lets it settle, and writes the bed as a packing file (a
LAMMPS data file, [output] packing); cases start from it, in tamp and, through `tamp
export-lammps`, in LAMMPS.

1. Five short stages (a measured profile, a force target met at once, a position target, a hold
   under the pressure servo, a release), step by step on 1 and 2 MPI ranks: every stage must take
   the same number of steps as tamp's, and the punch force and position must agree at every step
   to tamp's output precision (1e-6 of the peak). A bed of 700 spheres is chaotic: a rounding-level
   difference grows to per cent within a few thousand steps, so this is where exactness is tested.
2. The whole press (2 mm, about 16,000 steps), where the chaos has grown: four runs in each engine,
   at the case's time step and at three that differ by a few parts in 1e9. The mean curves must
   agree within 2 % of the peak force; each LAMMPS run must be within twice the scatter of tamp's
   own runs (or 2 %) of its tamp twin; LAMMPS on 1 and 2 ranks must agree within 2 %.

usage: test_die_press.py TAMP LAMMPS WORK_DIR   (LAMMPS: tamp_lammps, or lmp with
       TAMP_LAMMPS_PLUGIN set: plugin_route.py)
"""
import csv
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plugin_route  # noqa: E402

import numpy as np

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
packing = true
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


def bed_top(packing):
    """The top of the bed in a packing file (id type diameter density x y z)."""
    rows = pathlib.Path(packing).read_text().split("Atoms")[1].splitlines()
    return max(float(r.split()[6]) + 0.5 * float(r.split()[2]) for r in rows if len(r.split()) >= 7)


def curve(path, z_key, f_key):
    """The punch force against its position, as arrays in increasing position."""
    with open(path) as f:
        rows = sorted((float(r[z_key]), abs(float(r[f_key]))) for r in csv.DictReader(f))
    return np.array([z for z, _ in rows]), np.array([f for _, f in rows])


def within(c, z):
    """Which of the positions z lie in curve c's range."""
    return (z >= c[0][0]) & (z <= c[0][-1])


def compare(a, b):
    """Largest force difference of curve b from a, at a's points within b's range, and a's peak."""
    inside = within(b, a[0])
    worst = float(np.max(np.abs(np.interp(a[0][inside], *b) - a[1][inside])))
    return worst, float(a[1].max())


STAGES = """[powder]
material = "powder"
packing_file = "packing.data"
[[process]]
stage = "press"
profile = "profile.csv"
[[process]]
stage = "press"
velocity = "50 mm/s"
target_force = "1 mN"
[[process]]
stage = "press"
velocity = "50 mm/s"
target_position = "{target} m"
[[process]]
stage = "hold"
duration = "0.1 ms"
control = "pressure"
max_speed = "10 mm/s"
response_time = "0.05 ms"
[[process]]
stage = "release"
velocity = "50 mm/s"
unloaded_time = "0.02 ms"
[output]
dir = "stages"
every = "{dt!r} s"
"""
STEP_RTOL = 1e-6  # of the largest punch force: tamp writes 9 significant digits


def by_step(path, dt):
    """The last row of each step (LAMMPS prints again at the setup of every run)."""
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[round(float(r["time_s"]) / dt)] = r
    return rows


def check_stages(tamp, tamp_lammps, work, top, dt, env):
    """Five short stages, step for step: before the bed's chaos has grown (a few hundred steps),
    both engines must agree to tamp's output precision at every step, and end each stage at the
    same step: a measured punch profile, a force target already met when its stage begins (no
    step), a position target, a hold under the pressure servo, a release to its unloaded time."""
    (work / "profile.csv").write_text("time_s,displacement_m\n0,0\n0.0002,0.00001\n")
    (work / "stages.toml").write_text(CASE.format(rest=STAGES.format(target=f"{top - 0.04e-3:.10g}", dt=dt)))
    run([tamp, "run", "stages.toml", "--quiet", "--threads", "2"], work)
    ref = by_step(work / "stages" / "timeseries.csv", dt)
    with open(work / "stages" / "summary.json") as f:
        ref_steps = [s["steps"] for s in json.load(f)["stages"]]
    peak = max(abs(float(r["upper_punch_force_N"])) for r in ref.values())
    failures = []
    for ranks in (1, 2):
        table = f"stages_lammps_{ranks}.csv"
        run([tamp, "export-lammps", "stages.toml", "--out", f"stages_{ranks}.lmp", "--table", table], work)
        run(["mpirun", "-np", ranks, tamp_lammps, "-in", plugin_route.deck(work, f"stages_{ranks}.lmp"), "-log",
             f"stages_log_{ranks}.lammps", "-screen", "none"], work, env)
        got = by_step(work / table, dt)
        log = (work / f"stages_log_{ranks}.lammps").read_text()
        got_steps = [int(m) for m in re.findall(r"^Loop time of .* for (\d+) steps", log, re.M)]
        if got_steps != ref_steps:
            failures.append(f"stages, {ranks} rank(s): LAMMPS' runs took {got_steps} steps, tamp's stages {ref_steps}")
        if sorted(got) != sorted(ref):
            failures.append(f"stages, {ranks} rank(s): LAMMPS ran steps 0-{max(got)}, tamp 0-{max(ref)}")
            continue
        wrong_stage = [n for n in ref if ref[n]["stage"] != got[n]["stage"]]
        df = max(abs(float(ref[n]["upper_punch_force_N"]) - float(got[n]["upper_punch_force_N"])) for n in ref)
        dz = max(abs(float(ref[n]["upper_punch_z_m"]) - float(got[n]["upper_punch_z_m"])) for n in ref)
        print(f"stages of {got_steps} steps, LAMMPS on {ranks} rank(s) against tamp: force "
              f"{df:.3g} N ({df / peak:.2g} of the peak {peak:.4g} N), punch position {dz:.3g} m")
        if wrong_stage:
            failures.append(f"stages, {ranks} rank(s): steps {wrong_stage[:5]} in another stage")
        if not df <= STEP_RTOL * peak or not dz <= 1e-10:
            failures.append(f"stages, {ranks} rank(s): force {df:.3g} N, position {dz:.3g} m apart")
    return failures


def mean_curve(curves):
    """The mean force of several curves at the first one's positions (where all have one)."""
    z = curves[0][0]
    inside = np.all([within(c, z) for c in curves], axis=0)
    return z[inside], np.mean([np.interp(z[inside], *c) for c in curves], axis=0)


def main():
    tamp, tamp_lammps, work = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    (work / "fill.toml").write_text(CASE.format(rest=FILL))
    run([tamp, "run", "fill.toml", "--quiet", "--threads", "2"], work)
    shutil.copy(work / "fill" / "packing.data", work / "packing.data")  # the settled bed
    top = bed_top(work / "packing.data")
    target = top - 2.0e-3  # 2 mm of punch travel into the bed (about 16 %)
    (work / "press.toml").write_text(CASE.format(rest=PRESS.format(target=f"{target:.9g}")))
    deck = (work / "press_ref.lmp")
    run([tamp, "export-lammps", "press.toml", "--out", deck.name], work)
    dt = float(next(l.split()[1] for l in deck.read_text().splitlines() if l.startswith("timestep")))
    print(f"LAMMPS: {plugin_route.describe()}")
    failures = check_stages(tamp, tamp_lammps, work, top, dt, env)

    # The whole press, an ensemble of four in each engine: the case's time step and three that
    # differ from it by a few parts in 1e9.
    perturbations = (0.0, 1e-9, -1e-9, 3e-9)
    ours, theirs = [], []
    for k, eps in enumerate(perturbations):
        step = f"simulation.time_step={dt * (1 + eps)!r}"
        run([tamp, "run", "press.toml", "--quiet", "--threads", "2", "--output", f"press_{k}", "--set", step], work)
        ours.append(curve(work / f"press_{k}" / "timeseries.csv", "upper_punch_z_m", "upper_punch_force_N"))
        table = f"lammps_2_{k}.csv"
        run([tamp, "export-lammps", "press.toml", "--set", step, "--out", f"press_2_{k}.lmp", "--table", table], work)
        run(["mpirun", "-np", 2, tamp_lammps, "-in", plugin_route.deck(work, f"press_2_{k}.lmp"), "-log", f"log_2_{k}.lammps",
             "-screen", "none"], work, env)
        theirs.append(curve(work / table, "upper_punch_z_m", "upper_punch_force_N"))
    peak = float(ours[0][1].max())
    scatter = max(compare(ours[0], c)[0] for c in ours[1:])
    allowed = max(TOLERANCE * peak, 2.0 * scatter)
    print(f"tamp against tamp with the time step changed by 1e-9, -1e-9 and 3e-9: peak {peak:.5g} N, largest "
          f"difference {scatter:.4g} N ({100 * scatter / peak:.2f} % of the peak)")
    for k, (a, b) in enumerate(zip(ours, theirs)):
        worst, _ = compare(a, b)
        print(f"LAMMPS on 2 ranks against tamp, time step {k}: largest difference {worst:.4g} N "
              f"({100 * worst / peak:.3f} % of the peak; allowed {100 * allowed / peak:.2f} %)")
        if not worst <= allowed:
            failures.append(f"time step {k}: {worst:.4g} N, more than the {allowed:.4g} N allowed")
    worst, _ = compare(mean_curve(ours), mean_curve(theirs))
    print(f"the mean of the four in LAMMPS against the mean of the four in tamp: largest difference "
          f"{worst:.4g} N ({100 * worst / peak:.3f} % of the peak; allowed {100 * TOLERANCE:.0f} %)")
    if not worst <= TOLERANCE * peak:
        failures.append(f"means: {worst:.4g} N, more than {TOLERANCE:.0%} of the peak")

    run([tamp, "export-lammps", "press.toml", "--out", "press_1.lmp", "--table", "lammps_1.csv"], work)
    run([tamp_lammps, "-in", plugin_route.deck(work, "press_1.lmp"), "-log", "log_1.lammps", "-screen", "none"], work, env)
    worst, _ = compare(theirs[0], curve(work / "lammps_1.csv", "upper_punch_z_m", "upper_punch_force_N"))
    print(f"LAMMPS 2 ranks against 1 rank: largest difference {worst:.4g} N ({100 * worst / peak:.3g} %)")
    if not worst <= TOLERANCE * peak:
        failures.append(f"1 against 2 ranks: {worst:.4g} N")
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("OK: the EEPA die case agrees between LAMMPS + pair_style tamp (1 and 2 ranks) and tamp")


if __name__ == "__main__":
    main()
