#!/usr/bin/python3
"""A small die compaction run from the command line; its outputs are read back as a user would:
every .vtp with VTK's own XML reader, the .pvd series, summary.json, timeseries.csv, and the plots.
Usage: test_outputs.py TAMP WORKDIR"""
import csv
import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import vtk

tamp, work = sys.argv[1], Path(sys.argv[2])
root = Path(__file__).resolve().parent.parent.parent
case = root / "tests" / "data" / "small_die.toml"
out = work / "run"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


r = subprocess.run([tamp, "run", str(case), "--output", str(out), "--force", "--quiet",
                    "--threads", "2", "--fixed-threads"], capture_output=True, text=True, timeout=600)
check(r.returncode == 0, f"tamp run failed: {r.returncode} {r.stderr}")

# A second run into the same directory without --force is refused and leaves the results alone.
before = (out / "summary.json").read_text()
r2 = subprocess.run([tamp, "run", str(case), "--output", str(out), "--quiet"], capture_output=True, text=True)
check(r2.returncode != 0 and "--force" in r2.stderr, "an existing output directory was not protected")
check((out / "summary.json").read_text() == before, "summary.json changed")

summary = json.loads((out / "summary.json").read_text())
for key in ("peak_punch_pressure_Pa", "max_relative_density", "final_relative_density",
            "axial_elastic_recovery", "particles", "steps", "wall_clock_s",
            "particle_steps_per_second", "tamp_version"):
    check(key in summary, f"summary.json lacks {key}")
check(summary["particles"] == 400, "summary: particle count")
# The threads: the most allowed, and not chosen by timing (--fixed-threads): no steps per count.
threads = summary.get("threads", {})
check(threads == {"most": 2, "adapted": False}, f"summary threads: {threads}")

with open(out / "timeseries.csv", newline="") as f:
    rows = list(csv.DictReader(f))
for col in ("time_s", "stage", "upper_punch_z_m", "upper_punch_force_N", "lower_punch_force_N",
            "mean_punch_pressure_Pa", "die_wall_pressure_Pa", "bed_height_m", "relative_density",
            "kinetic_energy_J", "particle_contacts", "coordination_number", "stress_xx_Pa",
            "stress_zz_Pa", "stress_mean_Pa", "stress_von_mises_Pa"):
    check(col in rows[0], f"timeseries.csv lacks {col}")
check({r["stage"] for r in rows} == {"fill", "settle", "press", "hold", "release"}, "stages in series")
# The quasi-static indicators of the press: a small inertial number and kinetic energy against
# the punches' work (the first press rows, before the punch meets the bed, have no work yet).
# (The stage's last row has the punch stopped: I = 0 there.)
press = [r for r in rows if r["stage"] == "press" and float(r["upper_punch_force_N"]) > 1.0][:-1]
check(len(press) > 3, "press rows with load")
inertial = [float(r["inertial_number"]) for r in press]
ratio = [float(r["kinetic_to_punch_work"]) for r in press]
check(all(0.0 < i < 1e-2 for i in inertial), f"inertial number of the press: {min(inertial)}..{max(inertial)}")
check(all(0.0 < q < 0.05 for q in ratio), f"kinetic energy / punch work: {min(ratio)}..{max(ratio)}")

pvd = ET.parse(out / "particles.pvd").getroot()
datasets = pvd.findall("./Collection/DataSet")
check(len(datasets) >= 5, f"{len(datasets)} snapshots in the .pvd")
for ds in datasets:
    path = out / ds.get("file")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    poly = reader.GetOutput()
    check(poly.GetNumberOfPoints() == 400, f"{path.name}: {poly.GetNumberOfPoints()} points")
    check(poly.GetNumberOfVerts() == 400, f"{path.name}: {poly.GetNumberOfVerts()} vertices")
    pd = poly.GetPointData()
    for name, comps in (("radius", 1), ("velocity", 3), ("force", 3), ("material", 1), ("id", 1)):
        arr = pd.GetArray(name)
        check(arr is not None and arr.GetNumberOfComponents() == comps, f"{path.name}: array {name}")
    radius = pd.GetArray("radius")
    check(abs(radius.GetRange()[0] - 5e-4) < 1e-12, f"{path.name}: radius range {radius.GetRange()}")
    # Every particle is inside the die (radius 3.5 mm).
    b = poly.GetBounds()
    check(max(abs(b[0]), abs(b[1]), abs(b[2]), abs(b[3])) < 3.5e-3, f"{path.name}: bounds {b}")

# The contact network: one contacts_NNNN.vtp per particle snapshot, one line per contact. At the
# end of the press it carries the punch load: the vertical force the contacts crossing a
# horizontal plane transmit lies between the lower and the upper punch force (wall friction takes
# the difference along the height) and falls from top to bottom.
cpvd = ET.parse(out / "contacts.pvd").getroot().findall("./Collection/DataSet")
check([d.get("timestep") for d in cpvd] == [d.get("timestep") for d in datasets],
      "contacts.pvd and particles.pvd differ in their snapshots")
press_end = [r for r in rows if r["stage"] == "press"][-1]
t_press = float(press_end["time_s"])
at_press = min(cpvd, key=lambda d: abs(float(d.get("timestep")) - t_press))
reader = vtk.vtkXMLPolyDataReader()
reader.SetFileName(str(out / at_press.get("file")))
reader.Update()
net = reader.GetOutput()
cells = net.GetCellData()
for name in ("normal_force", "tangential_force", "overlap", "force", "material_i", "id_j"):
    check(cells.GetArray(name) is not None, f"contact network lacks {name}")
n_lines = net.GetNumberOfLines()
check(abs(n_lines - float(press_end["particle_contacts"])) <= 0, f"{n_lines} lines against "
      f"{press_end['particle_contacts']} contacts")
pts, force = net.GetPoints(), cells.GetArray("force")
z_top = max(pts.GetPoint(k)[2] for k in range(net.GetNumberOfPoints()))
transmitted = []
for frac in (0.25, 0.5, 0.75):
    z0, total = frac * z_top, 0.0
    for k in range(n_lines):
        za, zb = pts.GetPoint(2 * k)[2], pts.GetPoint(2 * k + 1)[2]
        if (za - z0) * (zb - z0) < 0:  # the force on the upper sphere, from the lower one
            total += force.GetTuple3(k)[2] * (1 if zb > za else -1)
    transmitted.append(total)
lower_f, upper_f = abs(float(press_end["lower_punch_force_N"])), abs(float(press_end["upper_punch_force_N"]))
check(all(0.9 * lower_f < t < 1.1 * upper_f for t in transmitted) and transmitted == sorted(transmitted),
      f"contact network transmits {transmitted} N between punch forces {lower_f}, {upper_f} N")

plot = subprocess.run([tamp, "plot", str(out)], capture_output=True, text=True, timeout=300)
check(plot.returncode == 0, f"tamp plot failed: {plot.stderr}")
for png in ("compaction_curve.png", "heckel.png", "pressures_vs_time.png", "size_classes.png",
            "density_profiles.png", "force_distributions.png"):
    p = out / png
    check(p.exists() and p.stat().st_size > 10000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n",
          f"{png} missing, empty or not a PNG")
bad = subprocess.run([tamp, "plot", str(work)], capture_output=True, text=True)
check(bad.returncode != 0 and "no timeseries.csv" in bad.stderr, "tamp plot of a directory without a run")

# Contacts by size class at every stage's end: one class here, well connected under the punch.
with open(out / "size_classes.csv", newline="") as f:
    classes = list(csv.DictReader(f))
check(len(classes) == len(summary["stages"]), f"size_classes.csv: {len(classes)} rows")
pressed = [c for c in classes if c["stage"] == "press"]
check(pressed and float(pressed[0]["coordination"]) > 3 and int(pressed[0]["particles"]) == 400
      and float(pressed[0]["mean_normal_force_N"]) > 0, f"size_classes.csv at the press: {pressed}")
check(all("size_classes" in st for st in summary["stages"]), "summary stages lack size_classes")

# Density profiles at every stage's end: the slices average to the bed's relative density (they
# cover it from the lower punch to its top), and the ring at the die wall is the loosest (the
# wall orders the layer next to it).
with open(out / "density_profiles.csv", newline="") as f:
    profiles = [r for r in csv.DictReader(f) if r["stage"] == "press"]
axial = [float(r["relative_density"]) for r in profiles if r["direction"] == "axial"]
radial = [float(r["relative_density"]) for r in profiles if r["direction"] == "radial"]
end_of_press = [r for r in rows if r["stage"] == "press"][-1]
check(len(axial) == 10 and abs(sum(axial) / 10 / float(end_of_press["relative_density"]) - 1) < 1e-3,
      f"density_profiles.csv axial {axial} against {end_of_press['relative_density']}")
check(len(radial) == 5 and radial[-1] < min(radial[:-1]), f"density_profiles.csv radial {radial}")

# The compaction equations of the press: a Heckel line with a positive yield pressure that fits
# well above the rearrangement, and a Kawakita limiting strain between 0 and 1.
heckel, kawakita = summary.get("heckel", {}), summary.get("kawakita", {})
check(heckel.get("yield_pressure_Pa", 0) > 0 and heckel.get("r2", 0) > 0.9 and heckel.get("points", 0) >= 3,
      f"summary heckel: {heckel}")
check(0 < kawakita.get("a", 0) < 1 and kawakita.get("b_per_Pa", 0) > 0, f"summary kawakita: {kawakita}")

for f in failures:
    print("FAIL", f)
print(f"{1 if not failures else 0} passed, {1 if failures else 0} failed")
sys.exit(1 if failures else 0)
