#!/usr/bin/python3
"""Each seed paper's system run with tamp, and the trends the paper reports checked.

Runs the case files of examples/seeds/ (with --set for each study's points), writes one figure
per seed and OUTDIR/results.md (the tables of docs/validation.md), and checks each seed's trend:
the direction and rough size of the effect the paper reports. A failed check is printed and the
exit status is 1.

  validate.py TAMP OUTDIR [--reduced] [--seed 000 --seed 002 ...]

--reduced runs the versions CI runs (tests/CMakeLists.txt: seeds.reduced, seeds.reduced_001,
seeds.reduced_003):
fewer particles and fewer points, seconds each, with the same checks. The full versions take
minutes each on 2 cores.
"""
import argparse
import csv
import json
import math
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


class Study:
    """One seed's runs, checks and report lines."""

    def __init__(self, tamp, out, reduced):
        self.tamp, self.out, self.reduced = tamp, out, reduced
        self.checks, self.lines = [], []

    def tamp_run(self, case, name, sets, failed_points_ok=False):
        """tamp run of case into OUT/name with the --set overrides; returns the output folder.
        failed_points_ok: a sweep whose failed points are marked in its sweep.csv (exit status 3)
        is a result too."""
        out = self.out / name
        cmd = [self.tamp, "run", str(HERE / case), "--force", "--quiet", "--output", str(out)]
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if failed_points_ok and r.returncode == 3 and (out / "sweep.csv").exists():
            return out
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stderr}")
        return out

    def contact(self, case, name, sets):
        """tamp contact of case's [contact_test] into OUT/name.csv with the --set overrides; returns
        its rows."""
        out = self.out / f"{name}.csv"
        cmd = [self.tamp, "contact", str(case), "--out", str(out)]
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stderr}")
        with out.open() as f:
            return list(csv.DictReader(f))

    def run(self, case, name, sets=()):
        """Runs case into OUT/name with the --set overrides; returns (summary, rows)."""
        out = self.tamp_run(case, name, sets)
        summary = json.loads((out / "summary.json").read_text())
        with (out / "timeseries.csv").open() as f:
            rows = list(csv.DictReader(f))
        return summary, rows

    def check(self, what, ok, detail):
        self.checks.append((what, bool(ok), detail))

    def table(self, header, rows):
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for r in rows:
            self.lines.append("| " + " | ".join(r) + " |")
        self.lines.append("")


def stage(summary, name):
    """The summary's record of the last stage called name."""
    return [s for s in summary["stages"] if s["stage"] == name][-1]


def stage_rows(rows, name):
    return [r for r in rows if r["stage"] == name]


def col(rows, key):
    return [float(r[key]) for r in rows]


# ------------------------------------------------------------------------------------------------
def seed_000(st):
    """So et al.: relative density against mold pressure, area factor, consolidation limit, and
    the relative Young's modulus from the elastic recovery."""
    case = "000_lps_periodic.toml"
    small = ["powder.count=150", "die.width_x=\"5 mm\""] if st.reduced else []
    pressures = [100, 400] if st.reduced else [50, 100, 200, 400, 600]
    law = ["contacts[0].so_equilibrium", "contacts[1].so_equilibrium"]

    def point(name, pressure, extra=()):
        s, rows = st.run(case, name, small + [f"process[2].target_pressure=\"{pressure} MPa\""] + list(extra))
        hold = stage_rows(rows, "hold")
        density = float(hold[-1]["relative_density"])
        recovery = s["axial_elastic_recovery"]
        # The relative Young's modulus (seed 000 Fig. 7b): the unloading from the mold pressure to
        # zero over the relative rebound of the height, against the LPS modulus (24 GPa).
        e_rel = pressure * 1e6 / recovery / 24e9 if recovery > 0 else float("nan")
        return density, recovery, e_rel

    base = [point(f"p{p}", p) for p in pressures]
    reference = pressures[-1] if st.reduced else 200
    areas = {2: base[pressures.index(reference)][0]}
    for a in ([4] if st.reduced else [1, 4]):
        areas[a] = point(f"area{a}_p{reference}", reference,
                         [f"{k}.area_factor={a}" for k in law])[0]
    high = pressures[-1]
    limits = {0.6: base[-1][0]}
    # Reduced: 0.4 against 0.6. At 400 MPa and 150 spheres the 0.8 cap binds on few contacts: over
    # fill seeds 42 and 1-5 it gave 0.727-0.752 against 0.6's 0.727-0.740 and reversed the order in
    # one fill (seed 3), while 0.4 lay 0.013-0.031 below 0.6 in all six.
    for c in ([0.4] if st.reduced else [0.4, 0.8]):
        limits[c] = point(f"limit{c}_p{high}", high, [f"{k}.consolidation_limit={c}" for k in law])[0]

    dens = [b[0] for b in base]
    st.check("000: the solid fraction rises with the mold pressure", dens == sorted(dens),
             f"{dict(zip(pressures, [round(d, 4) for d in dens]))}")
    st.check("000: a larger area factor resists compaction (Fig. 8a)", areas[4] < areas[2],
             f"area factor 2: {areas[2]:.4f}, 4: {areas[4]:.4f} at {reference} MPa")
    by_limit = [limits[c] for c in sorted(limits)]
    st.check("000: a larger consolidation limit compacts further (Fig. 8b)",
             all(a < b for a, b in zip(by_limit, by_limit[1:])),
             ", ".join(f"limit {c}: {limits[c]:.4f}" for c in sorted(limits)) + f" at {high} MPa")
    e_rel = [b[2] for b in base]
    st.check("000: the relative Young's modulus rises with the solid fraction (Fig. 7b)",
             e_rel[-1] > e_rel[0], f"{[round(e, 3) for e in e_rel]}")

    st.lines.append("Mold pressure sweep (area factor 2, spring factor 5, consolidation limit 0.6):")
    st.lines.append("")
    st.table(["mold pressure [MPa]", "solid fraction at the hold", "elastic recovery",
              "E_eff / E_LPS"],
             [[str(p), f"{d:.3f}", f"{r:.4f}", f"{e:.3f}"] for p, (d, r, e) in zip(pressures, base)])
    st.table(["area factor", f"solid fraction at {reference} MPa"],
             [[str(a), f"{d:.3f}"] for a, d in sorted(areas.items())])
    st.table(["consolidation limit", f"solid fraction at {high} MPa"],
             [[str(c), f"{d:.3f}"] for c, d in sorted(limits.items())])

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(pressures, dens, "o-", label="area factor 2, limit 0.6")
    for a, d in areas.items():
        if a != 2:
            ax[0].plot([reference], [d], "s", label=f"area factor {a}")
    for c, d in limits.items():
        if c != 0.6:
            ax[0].plot([high], [d], "^", label=f"consolidation limit {c}")
    ax[0].set_xlabel("mold pressure [MPa]")
    ax[0].set_ylabel("solid fraction at the mold pressure [-]")
    ax[0].legend()
    ax[1].plot(dens, e_rel, "o-")
    ax[1].set_xlabel("solid fraction [-]")
    ax[1].set_ylabel("E_eff / E_LPS [-] (from the elastic recovery)")
    fig.suptitle("Seed 000: LPS in a periodic box (So et al. Figs. 7b, 8)")
    fig.tight_layout()
    fig.savefig(st.out / "seed_000.png", dpi=110)
    plt.close(fig)
    seed_000_viscoelastic(st)


def seed_000_viscoelastic(st):
    """So et al. Fig. 9a: the pressing time against the viscoelastic response time. One LPS contact
    of the law in its viscoelastic mode (F_th = 0, t_rel the Maxwell time, no fusion, no damping:
    restitution 1, so that only the law relaxes) pressed to
    20 um and back, each way in the time t_p; t_p / t_rel from 0.1 to 100, and t_rel = 1 s for the
    elastic limit. A Maxwell element of a linear spring gives F_peak / F_elastic = (1 - e^-r) / r."""
    case = HERE.parent / "die_so_equilibrium.toml"
    t_rel, depth = 20e-6, 20e-6
    law = "contacts[0].so_equilibrium"

    def press(name, ratio, relaxation):
        rate = depth / (ratio * t_rel)
        rows = st.contact(case, name, [
            f"{law}.mode=viscoelastic", f"{law}.relaxation_time={relaxation!r}",
            "contacts[0].restitution=1.0",
            "materials.lps.fuses=false", "contact_test.time_step=\"0.05 us\"",
            f"contact_test.path=[{{ overlap = {depth!r}, rate = {rate!r} }}, "
            f"{{ overlap = 0.0, rate = {rate!r} }}]"])
        return ([float(r["overlap_m"]) for r in rows], [float(r["normal_force_N"]) for r in rows])

    ratios = [0.1, 1.0, 10.0, 100.0]
    elastic = max(press("fig9_elastic", 1.0, 1.0)[1])
    curves = {r: press(f"fig9_ratio_{r:g}", r, t_rel) for r in ratios}
    peak = [max(curves[r][1]) / elastic for r in ratios]
    maxwell = [(1.0 - math.exp(-r)) / r for r in ratios]
    st.check("000: a press slow against the viscoelastic time relaxes the contact force (Fig. 9)",
             peak == sorted(peak, reverse=True) and peak[0] > 0.9 and peak[-1] < 0.05,
             "F_peak / F_elastic " + ", ".join(f"{p:.3f} at t_p/t_rel = {r:g}" for p, r in zip(peak, ratios)))
    st.lines.append("Viscoelastic contact (Fig. 9a): one LPS contact pressed to 20 um and back, each way in "
                    "t_p, Maxwell time t_rel = 20 us:")
    st.lines.append("")
    st.table(["t_p / t_rel", "F_peak / F_elastic", "Maxwell element, linear spring"],
             [[f"{r:g}", f"{p:.3f}", f"{m:.3f}"] for r, p, m in zip(ratios, peak, maxwell)])

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for r in ratios:
        overlap, force = curves[r]
        ax[0].plot([o * 1e6 for o in overlap], force, label=f"t_p / t_rel = {r:g}")
    ax[0].set_xlabel("overlap [um]")
    ax[0].set_ylabel("normal force [N]")
    ax[0].legend()
    ax[1].semilogx(ratios, peak, "o-", label="tamp, So et al. law (viscoelastic)")
    fine = [10 ** (k / 20.0) for k in range(-20, 41)]
    ax[1].semilogx(fine, [(1.0 - math.exp(-r)) / r for r in fine], "--",
                   label="Maxwell element, linear spring")
    ax[1].set_xlabel("pressing time / viscoelastic time t_p / t_rel [-]")
    ax[1].set_ylabel("F_peak / F_elastic [-]")
    ax[1].legend()
    fig.suptitle("Seed 000: pressing time against the viscoelastic response time (So et al. Fig. 9a)")
    fig.tight_layout()
    fig.savefig(st.out / "seed_000_viscoelastic.png", dpi=110)
    plt.close(fig)
    if not st.reduced:
        seed_000_viscoelastic_bed(st)


def seed_000_viscoelastic_bed(st):
    """So et al. Fig. 9b: the same on the compaction. The periodic LPS box in the law's viscoelastic
    mode, pressed from 2 to 100 MPa at 1 m/s (about 1-2 ms), for Maxwell times from 2 us to 2 ms:
    a bed whose contacts relax within the press compacts further at the same pressure. Full runs
    only (4 runs of 3-6 s even at 150 particles)."""
    case = "000_lps_periodic.toml"
    law = ["contacts[0].so_equilibrium", "contacts[1].so_equilibrium"]
    times = {"2 us": 2e-6, "20 us": 2e-5, "200 us": 2e-4, "2 ms": 2e-3}
    results = {}
    for label, t_rel in times.items():
        sets = ["powder.count=150", "die.width_x=\"5 mm\"", "process[2].target_pressure=\"100 MPa\""]
        sets += [f"{k}.mode=viscoelastic" for k in law] + [f"{k}.relaxation_time={t_rel!r}" for k in law]
        s, rows = st.run(case, f"fig9b_{label.replace(' ', '')}", sets)
        second = [x for x in s["stages"] if x["stage"] == "press"][1]
        press = [r for r in stage_rows(rows, "press") if float(r["time_s"]) >= second["start_s"]]
        results[label] = (second["end_s"] - second["start_s"], col(press, "mean_punch_pressure_Pa"),
                          col(press, "relative_density"))
    final = [results[k][2][-1] for k in times]
    st.check("000: a bed whose contacts relax within the press compacts further (Fig. 9b)",
             final == sorted(final, reverse=True) and final[0] - final[-1] > 0.1,
             ", ".join(f"{d:.3f} at t_rel = {k}" for d, k in zip(final, times)) + " (100 MPa)")
    st.lines.append("Viscoelastic bed (Fig. 9b): the periodic box pressed from 2 to 100 MPa at 1 m/s:")
    st.lines.append("")
    st.table(["t_rel", "press time t_p [ms]", "t_p / t_rel", "solid fraction at 100 MPa"],
             [[k, f"{results[k][0] * 1e3:.2f}", f"{results[k][0] / t:.3g}", f"{results[k][2][-1]:.3f}"]
              for k, t in times.items()])
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, t in times.items():
        tp, pressure, density = results[k]
        ax.plot([p / 1e6 for p in pressure], density, label=f"t_rel = {k} (t_p / t_rel = {tp / t:.3g})")
    ax.set_xlabel("mean punch pressure [MPa]")
    ax.set_ylabel("solid fraction [-]")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("Seed 000: viscoelastic bed pressed at 1 m/s (So et al. Fig. 9b)", fontsize=10)
    fig.tight_layout()
    fig.savefig(st.out / "seed_000_viscoelastic_bed.png", dpi=110)
    plt.close(fig)


# ------------------------------------------------------------------------------------------------
PSD_CLASSES_UM = [303, 681, 840, 969, 1086, 1206, 1338, 1494, 1713, 2049]  # seed 002 x3
PSD_RANGES = {1: (5, 5), 3: (3, 5), 5: (3, 7), 7: (2, 8), 9: (1, 9)}  # first..last class index


def psd(n):
    lo, hi = PSD_RANGES[n]
    k = hi - lo + 1
    fractions = [1.0 / k] * (k - 1)
    fractions.append(1.0 - sum(fractions))  # equal mass fractions that sum to 1 exactly
    classes = ", ".join(f"{{ diameter = \"{d} um\", fraction = {f!r} }}"
                        for d, f in zip(PSD_CLASSES_UM[lo:hi + 1], fractions))
    return f"powder.size_classes=[{classes}]"


def seed_002(st):
    """Maltodextrin: JKR against EEPA (elastic recovery), and the PSD's effect with JKR."""
    # Reduced: a smaller die, PSD 7 as the broad one (its smallest class sets a 1.2 x longer time
    # step than PSD 9's), the settle cut at 5 ms (the ballistic bed is at rest from the start), and
    # the punch's travel to 5.3 mm (a relative density of 0.62: 142 spheres of PSD 1 across a
    # 7 mm die chain beyond 0.9 R* at 0.64).
    small = (["die.radius=\"3.5 mm\"", "powder.mass=\"0.17 g\"", "process[1].max_duration=0.005",
              "process[2].target_position=\"5.3 mm\""]
             if st.reduced else [])
    widths = [1, 7] if st.reduced else [1, 3, 5, 7, 9]

    def point(case, name, n):
        s, rows = st.run(case, name, small + [psd(n)])
        settled = float(stage_rows(rows, "settle")[-1]["relative_density"])
        return {"fill": settled, "max": s["max_relative_density"], "final": s["final_relative_density"],
                "recovery": s["axial_elastic_recovery"], "peak": s["peak_punch_pressure_Pa"],
                "particles": s["particles"], "classes": stage(s, "press")["size_classes"],
                "contacts": float(stage_rows(rows, "press")[-1]["particle_contacts"]), "rows": rows}

    jkr = {n: point("002_maltodextrin_jkr.toml", f"jkr_psd{n}", n) for n in widths}
    eepa = point("002_maltodextrin_eepa.toml", f"eepa_psd{widths[-1]}", widths[-1])
    narrow, broad = jkr[widths[0]], jkr[widths[-1]]

    st.check("002: EEPA recovers far less than JKR (paper: about 16 % against 45 %)",
             eepa["recovery"] < 0.6 * broad["recovery"],
             f"JKR {broad['recovery']:.3f}, EEPA {eepa['recovery']:.3f}")
    st.check("002: the broad PSD ends denser than the narrow one (Fig. 10)",
             broad["final"] > narrow["final"],
             f"PSD {widths[0]}: {narrow['final']:.4f}, PSD {widths[-1]}: {broad['final']:.4f}")
    # The same punch travel for every PSD (the paper's protocol): the broad bed's denser network
    # carries the travel at a lower stress and springs back less.
    st.check("002: the broad PSD recovers less than the narrow one (Fig. 11)",
             broad["recovery"] < 0.95 * narrow["recovery"],
             f"PSD {widths[0]}: {narrow['recovery']:.4f}, PSD {widths[-1]}: {broad['recovery']:.4f}")
    peak_line = ("Peak punch pressure by PSD at the same travel (the paper: it falls as the PSD "
                 "widens, Sec. 4.1.3.1): "
                 + ", ".join(f"PSD {n} {jkr[n]['peak'] / 1e6:.2f} MPa" for n in widths))
    if st.reduced:  # 142 and 180 spheres: the peak scatters by as much as the effect (not checked)
        st.lines.append(peak_line + " (not checked in the reduced bed)")
        st.lines.append("")
    else:
        st.check("002: the broad PSD reaches the same height at a lower peak pressure (Sec. 4.1.3.1)",
                 broad["peak"] < 0.9 * narrow["peak"], peak_line)
    cls = sorted(broad["classes"], key=lambda c: c["diameter_m"])
    st.check("002: the largest particles have the most contacts (Fig. 14)",
             cls[-1]["coordination"] > 1.5 * cls[0]["coordination"],
             f"smallest {cls[0]['coordination']:.2f}, largest {cls[-1]['coordination']:.2f}")

    st.lines.append(f"JKR against EEPA (PSD {widths[-1]}, the same punch travel):")
    st.lines.append("")
    st.table(["law", "particles", "settled density", "max density", "final density",
              "elastic recovery", "contacts at the peak"],
             [[name, str(r["particles"]), f"{r['fill']:.3f}", f"{r['max']:.3f}", f"{r['final']:.3f}",
               f"{r['recovery']:.3f}", f"{r['contacts']:.0f}"]
              for name, r in (("JKR", broad), ("EEPA", eepa))])
    st.lines.append("The PSDs with JKR:")
    st.lines.append("")
    st.table(["PSD", "classes [um, x3]", "particles", "settled density", "peak pressure [MPa]",
              "max density", "final density", "elastic recovery",
              "coordination smallest / largest class"],
             [[str(n), f"{PSD_CLASSES_UM[PSD_RANGES[n][0]]}-{PSD_CLASSES_UM[PSD_RANGES[n][1]]}",
               str(r["particles"]), f"{r['fill']:.3f}", f"{r['peak'] / 1e6:.2f}", f"{r['max']:.3f}",
               f"{r['final']:.3f}", f"{r['recovery']:.3f}",
               "{:.1f} / {:.1f}".format(*[c["coordination"] for c in
                                          (min(r["classes"], key=lambda c: c["diameter_m"]),
                                           max(r["classes"], key=lambda c: c["diameter_m"]))])]
              for n, r in jkr.items()])

    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    for name, r in (("JKR", broad), ("EEPA", eepa)):
        t = col(r["rows"], "time_s")
        ax[0].plot([1e3 * x for x in t], [1e3 * h for h in col(r["rows"], "bed_height_m")], label=name)
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("bed height [mm]")
    ax[0].set_title(f"PSD {widths[-1]}: JKR against EEPA (Fig. 17)")
    ax[0].legend()
    ax[1].plot(widths, [jkr[n]["final"] for n in widths], "o-", label="final")
    ax[1].plot(widths, [jkr[n]["fill"] for n in widths], "s--", label="settled")
    ax[1].set_xlabel("PSD")
    ax[1].set_ylabel("relative density [-]")
    ax1b = ax[1].twinx()
    ax1b.plot(widths, [jkr[n]["recovery"] for n in widths], "^:", color="C3", label="recovery")
    ax1b.set_ylabel("elastic recovery [-]", color="C3")
    handles = ax[1].get_legend_handles_labels()[0] + ax1b.get_legend_handles_labels()[0]
    ax[1].legend(handles, [h.get_label() for h in handles], loc="center left")
    ax[1].set_title("JKR: density and recovery by PSD (Figs. 10-11)")
    ax[2].plot([1e6 * c["diameter_m"] for c in cls], [c["coordination"] for c in cls], "o-")
    ax[2].set_xlabel("diameter [um]")
    ax[2].set_ylabel("contacts per particle at the peak [-]")
    ax[2].set_title(f"PSD {widths[-1]}, JKR: coordination by size (Fig. 14)")
    fig.tight_layout()
    fig.savefig(st.out / "seed_002.png", dpi=110)
    plt.close(fig)


# ------------------------------------------------------------------------------------------------
def at_density(rows, d, key):
    """The value of key where the loading first reaches relative density d (linear between rows)."""
    for a, b in zip(rows, rows[1:]):
        da, db = float(a["relative_density"]), float(b["relative_density"])
        if da <= d <= db and db > da:
            w = (d - da) / (db - da)
            return (1 - w) * float(a[key]) + w * float(b[key])
    return float("nan")


def seed_004(st):
    """WC-Co granules: punch and radial pressures against D for three wall frictions."""
    # Reduced: the seed's own bed, pressed to 15 MPa instead of 40 (D = 0.36 at least). A smaller
    # bed does not show the radial pressure's independence: with 200 or 400 granules (5 or 7
    # across the die) it rose by 25 % from wall friction 0.2 to 0.4, over five fills each
    # (docs/validation.md).
    small = ['process[2].target_pressure="15 MPa"'] if st.reduced else []
    granule = 0.48  # the granules' own relative density: D = 0.48 x packing fraction
    frictions = [0.2, 0.4] if st.reduced else [0.2, 0.3, 0.4]
    runs = {}
    for mu in frictions:
        s, rows = st.run("004_wc_co_granules.toml", f"mu{mu}", small + [f"contacts[1].friction={mu}"])
        runs[mu] = (s, stage_rows(rows, "press"))
    d_ref = 0.33  # D: packing 0.69, between the first load and the end
    table = []
    for mu, (s, press) in runs.items():
        p = {k: at_density(press, d_ref / granule, k) for k in
             ("upper_punch_pressure_Pa", "lower_punch_pressure_Pa", "die_wall_pressure_Pa")}
        loaded = next(float(r["relative_density"]) for r in press if float(r["upper_punch_pressure_Pa"]) > 0.1e6)
        runs[mu] = runs[mu] + (p, loaded)
        table.append([str(mu), f"{granule * loaded:.3f}", f"{p['upper_punch_pressure_Pa'] / 1e6:.2f}",
                      f"{p['lower_punch_pressure_Pa'] / 1e6:.2f}", f"{p['die_wall_pressure_Pa'] / 1e6:.2f}",
                      f"{p['lower_punch_pressure_Pa'] / p['upper_punch_pressure_Pa']:.3f}",
                      f"{granule * s['max_relative_density']:.3f}"])
    ratio = [runs[mu][2]["lower_punch_pressure_Pa"] / runs[mu][2]["upper_punch_pressure_Pa"] for mu in frictions]
    st.check("004: the lower punch carries less as the wall friction grows", ratio == sorted(ratio, reverse=True)
             and ratio[0] - ratio[-1] > 0.05, f"lower/upper at D = {d_ref}: {[round(x, 3) for x in ratio]}")
    # The spread over the wall frictions (largest / smallest pressure at the same D), averaged over
    # D = 0.31 ... 0.35: near D = 0.33 a pressure grows by a third per 0.01 in D, so one density
    # alone would weigh a fill's last grains. Over three fills of the seed's bed the radial spread
    # was 1.05-1.08 and the upper punch's 1.20-1.22.
    window = [0.31, 0.32, 0.33, 0.34, 0.35]

    def spread(key):
        per_d = []
        for d in window:
            values = [at_density(runs[mu][1], d / granule, key) for mu in frictions]
            per_d.append(max(values) / min(values))
        return sum(per_d) / len(per_d)

    radial, upper = spread("die_wall_pressure_Pa"), spread("upper_punch_pressure_Pa")
    st.check("004: the radial pressure is nearly independent of the wall friction (Fig. 11)",
             radial < 1.2 and radial < upper - 0.05,
             f"largest/smallest over the wall frictions at D = 0.31-0.35: radial {radial:.3f}, upper punch {upper:.3f}")
    st.lines.append(f"Pressures where the loading passes D = {d_ref} (D = 0.48 x the granules' packing fraction):")
    st.lines.append("")
    st.table(["wall friction", "D at 0.1 MPa", "upper [MPa]", "lower [MPa]", "radial [MPa]", "lower/upper",
              "D at the end"], table)

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for mu, (s, press, *_rest) in runs.items():
        d = [granule * x for x in col(press, "relative_density")]
        ax[0].plot(d, [x / 1e6 for x in col(press, "upper_punch_pressure_Pa")], label=f"upper, mu_wall {mu}")
        ax[0].plot(d, [x / 1e6 for x in col(press, "lower_punch_pressure_Pa")], "--", label=f"lower, mu_wall {mu}")
        ax[1].plot(d, [x / 1e6 for x in col(press, "die_wall_pressure_Pa")], label=f"mu_wall {mu}")
    for a, what in ((ax[0], "punch pressure [MPa]"), (ax[1], "radial (die-wall) pressure [MPa]")):
        a.set_xlabel("relative density D [-]")
        a.set_ylabel(what)
        a.set_xlim(0.25, None)
        a.legend(fontsize=8)
    fig.suptitle("Seed 004: WC-Co powder A, single-action pressing (Figs. 10-11)")
    fig.tight_layout()
    fig.savefig(st.out / "seed_004.png", dpi=110)
    plt.close(fig)

# ------------------------------------------------------------------------------------------------
def sweep(st, case, name, sets=()):
    """Runs a case with a [sweep] into OUT/name; returns the rows of its sweep.csv of the points
    that finished, and notes each failed point (its message) in the report."""
    out = st.tamp_run(case, name, sets, failed_points_ok=True)
    with (out / "sweep.csv").open() as f:
        rows = list(csv.DictReader(f))
    for k, r in enumerate(rows):
        if r["status"] != "ok":
            why = (out / f"point_{k:02}" / "point_failed.txt").read_text().strip()
            st.lines.append(f"- {name}: the point {next(iter(r.values()))} failed: {why}")
            print(f"note: {name}: point {k} failed: {why}")
    return [r for r in rows if r["status"] == "ok"], out


def seed_001(st):
    """Avicel PH102: the tensile strength of the compact rises with the compaction pressure."""
    # Reduced: the same bed, the lowest and the third pressure (5 and 15 MPa: 20 MPa reaches the
    # overlap limit 0.8 R* in some fills, and its strength scatters most), and the settle cut at
    # 5 ms of its 18 (15 / 5 MPa strength ratios over three fills: 2.22, 2.81, 2.26 against the
    # full settle's 2.14, 2.80, 1.99).
    small = (['sweep.values=["5 MPa", "15 MPa"]', "process[1].max_duration=0.005"]
             if st.reduced else [])
    rows, _ = sweep(st, "001_avicel_tensile.toml", "sweep", small)
    if len(rows) < 2:
        st.check("001: the tensile strength rises with the compaction pressure (Fig. 13)", False,
                 f"{len(rows)} point(s) finished: no trend to check")
        return
    key = next(k for k in rows[0] if k.endswith("tensile.tensile_strength_Pa"))
    p = [float(r["process[3].target_pressure_Pa"]) / 1e6 for r in rows]
    strength = [float(r[key]) / 1e3 for r in rows]
    density = [float(r["max_relative_density"]) for r in rows]
    n = len(p)
    mp, ms = sum(p) / n, sum(strength) / n
    slope = sum((a - mp) * (b - ms) for a, b in zip(p, strength)) / sum((a - mp) ** 2 for a in p)
    st.check("001: the tensile strength rises with the compaction pressure (Fig. 13): the highest "
             "pressure's at least 1.5 x the lowest's, and a rising fit",
             strength[-1] > 1.5 * strength[0] and slope > 0.0,
             f"{dict(zip(p, [round(x, 2) for x in strength]))} kPa, ratio "
             f"{strength[-1] / strength[0]:.2f}, slope {slope:.2f} kPa/MPa")
    st.table(["compaction pressure [MPa]", "relative density at the peak", "tensile strength [kPa]"],
             [[f"{a:g}", f"{d:.3f}", f"{b:.2f}"] for a, d, b in zip(p, density, strength)])
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(p, strength, "o-")
    ax.set_xlabel("compaction pressure [MPa]")
    ax.set_ylabel("tensile strength [kPa]")
    ax.set_title("Seed 001: Avicel, axial tensile strength (Fig. 13)")
    fig.tight_layout()
    fig.savefig(st.out / "seed_001.png", dpi=110)
    plt.close(fig)


def seed_003(st):
    """Limestone: the flow function with Luding's law and with EEPA."""
    # Reduced: EEPA alone (Luding's rise is example.flow_function's), 1,000 spheres in a die of
    # the same fill height, the lowest and highest consolidation stress. 600 spheres in a 3.3 mm
    # die are too few: a chain of 6 spheres across carries 0.5 R* at 300 kPa.
    small = ["powder.count=1000", "die.radius=\"4.2 mm\"", "sweep.values=[\"40 kPa\", \"360 kPa\"]"]
    curves = {}
    for law in (("eepa",) if st.reduced else ("luding", "eepa")):
        _, out = sweep(st, f"003_limestone_{law}.toml", law, small if st.reduced else ())
        with (out / "flow_function.csv").open() as f:
            ff = list(csv.DictReader(f))
        s1 = [float(r["consolidation_stress_Pa"]) / 1e3 for r in ff]
        sc = [float(r["unconfined_yield_strength_Pa"]) / 1e3 for r in ff]
        curves[law] = (s1, sc, [float(r["flowability_ffc"]) for r in ff])
        st.check(f"003 ({law}): the unconfined yield strength rises with the consolidation stress (Fig. 2)",
                 sc == sorted(sc) and sc[-1] > 2 * sc[0], f"{[round(x, 4) for x in sc]} kPa at {s1} kPa")
    st.table(["law", "consolidation stress [kPa]", "unconfined yield strength [kPa]", "ffc"],
             [[law, f"{a:.0f}", f"{b:.4g}", f"{c:.3g}"] for law, (s1, sc, ffc) in curves.items()
              for a, b, c in zip(s1, sc, ffc)])
    fig, ax = plt.subplots(figsize=(5, 4))
    for law, (s1, sc, _) in curves.items():
        ax.plot(s1, sc, "o-", label=law)
    top = max(max(c[0]) for c in curves.values())
    for ffc in (1, 2, 4, 10):
        ax.plot([0, top], [0, top / ffc], ":", color="grey", lw=0.8)
        ax.annotate(f"ffc {ffc}", (top, top / ffc), fontsize=7, color="grey")
    ax.set_xlabel("consolidation stress sigma_1 [kPa]")
    ax.set_ylabel("unconfined yield strength sigma_c [kPa]")
    ax.set_title("Seed 003: limestone flow function (Fig. 2)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(st.out / "seed_003.png", dpi=110)
    plt.close(fig)


SEEDS = {"000": seed_000, "001": seed_001, "002": seed_002, "003": seed_003, "004": seed_004}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tamp")
    ap.add_argument("outdir", type=pathlib.Path)
    ap.add_argument("--reduced", action="store_true")
    ap.add_argument("--seed", action="append", choices=sorted(SEEDS))
    a = ap.parse_args()
    report, failed = [], 0
    for name in a.seed or sorted(SEEDS):
        out = a.outdir / f"seed_{name}"
        out.mkdir(parents=True, exist_ok=True)
        st = Study(a.tamp, out, a.reduced)
        SEEDS[name](st)
        report += [f"## Seed {name}", ""] + st.lines
        for what, ok, detail in st.checks:
            print(f"{'ok  ' if ok else 'FAIL'} {what}: {detail}")
            report.append(f"- {'passes' if ok else 'FAILS'}: {what}: {detail}")
            failed += not ok
        report.append("")
    (a.outdir / "results.md").write_text("\n".join(report) + "\n")
    print(f"{failed} check(s) failed; tables in {a.outdir / 'results.md'}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
