#!/usr/bin/env python3
"""pair_style tamp and fix tamp/wall in LAMMPS give tamp's own single-contact curve, for every law.

For each law's example case, `tamp export-lammps` writes the LAMMPS deck of its [contact_test]
(two spheres driven through the same overlap path at the same time step), LAMMPS runs it, and
`tamp contact` runs the same test in tamp's single-contact lab. The same again with the test's
geometry set to sphere-wall (one sphere driven against a fix tamp/wall plane). The normal and
tangential forces must agree step by step: the law functions are the same, only the engine
around them differs (positions integrated by LAMMPS' fix move, the state kept in LAMMPS'
neighbour history or the wall fix's per-atom history).

usage: test_contact_curves.py TAMP TAMP_LAMMPS EXAMPLES_DIR WORK_DIR
"""
import csv
import itertools
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plugin_route  # noqa: E402

# One example per law, each with a loading-unloading [contact_test] path.
CASES = {
    "hertz_mindlin": "die_compaction.toml",
    "luding": "die_luding.toml",
    "eepa": "die_eepa.toml",
    "jkr": "die_jkr.toml",
    "so_equilibrium": "die_so_equilibrium.toml",
    "storakers": "die_storakers.toml",
    "tabulated": "die_tabulated.toml",
}
RTOL = 1e-6  # of the curve's largest force: positions in LAMMPS carry their own rounding


def run(cmd, cwd):
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, cmd))} exited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def read(path, columns):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [tuple(float(r[c]) for c in columns) for r in rows]


def main():
    tamp, tamp_lammps, examples, work = (pathlib.Path(a).resolve() for a in sys.argv[1:5])
    work.mkdir(parents=True, exist_ok=True)
    failures = []
    print(f"LAMMPS: {plugin_route.describe()}")
    for (law, name), geometry in itertools.product(CASES.items(), ("sphere-sphere", "sphere-wall")):
        case = examples / name
        label = law if geometry == "sphere-sphere" else f"{law} (wall)"
        d = work / law / geometry
        d.mkdir(parents=True, exist_ok=True)
        sets = ["--set", f"contact_test.geometry={geometry}"]
        run([tamp, "export-lammps", case, "--contact-test", *sets, "--out", "deck.lmp", "--table", "lammps.csv"], d)
        run([tamp_lammps, "-in", plugin_route.deck(d, "deck.lmp"), "-log", "none", "-screen", "none"], d)
        run([tamp, "contact", case, *sets, "--out", "tamp.csv"], d)
        ref = read(d / "tamp.csv", ["overlap_m", "normal_force_N", "tangential_force_N"])
        got = read(d / "lammps.csv", ["overlap_m", "normal_force_N", "tangential_force_N"])
        # LAMMPS also prints at the setup of each run (one per segment of the path), before
        # the run's first step. Drop those rows.
        runs = [int(line.split()[1]) for line in open(d / "deck.lmp") if line.startswith("run ")]
        steps, k = [], 0
        for n in runs:
            steps += got[k + 1:k + 1 + n]
            k += 1 + n
        got = steps
        if len(got) != len(ref):
            failures.append(f"{label}: {len(got)} LAMMPS steps against {len(ref)} in tamp's lab")
            continue
        scale = max(abs(r[1]) for r in ref)
        # At a turn of the path (the overlap at a segment's target) a history law picks its
        # branch by comparing the overlap with the largest one reached; LAMMPS' positions differ
        # from the lab's overlaps by an ulp (1e-19 m), so at those steps alone either branch
        # may be taken. They are reported, and excluded from the comparison.
        targets = [float(line.split("overlap of ")[1].split()[0])
                   for line in open(d / "deck.lmp") if line.startswith("# segment")]
        at_turn = [any(abs(r[0] - t) < 1e-15 for t in targets) for r in ref]
        diffs = [max(abs(g[1] - r[1]), abs(g[2] - r[2])) for g, r in zip(got, ref)]
        turns = sum(1 for dv, t in zip(diffs, at_turn) if t and dv > RTOL * scale)
        worst = max(dv for dv, t in zip(diffs, at_turn) if not t)
        worst_overlap = max(abs(g[0] - r[0]) for g, r in zip(got, ref))
        fmin = min(r[1] for r in ref)
        print(f"{label:22s} {len(ref):6d} steps, peak {scale:.6g} N, least {fmin:.6g} N: "
              f"largest force difference {worst:.3g} N ({worst / scale:.2g} of the peak), "
              f"overlaps within {worst_overlap:.2g} m; {turns} step(s) at a turn of the path differ")
        if turns > len(targets):
            failures.append(f"{label}: {turns} steps differ at the path's {len(targets)} turns")
        if not worst <= RTOL * scale:
            failures.append(f"{label}: forces differ by {worst:.3g} N, more than {RTOL:g} of {scale:.6g} N")
    # A pair of atom types whose materials have no [[contacts]] entry is refused by name.
    d = work / "hertz_mindlin" / "sphere-sphere"
    deck = (d / "deck.lmp").read_text()
    (d / "no_law.lmp").write_text(deck.replace("create_box 1 box", "create_box 2 box")
                                  .replace("pair_coeff * * powder", "pair_coeff * * powder steel"))
    r = subprocess.run([str(tamp_lammps), "-in", plugin_route.deck(d, "no_law.lmp"), "-log", "none"], cwd=d,
                       capture_output=True, text=True)
    if r.returncode == 0 or "no [[contacts]] entry for the pair ['steel', 'steel']" not in r.stdout + r.stderr:
        failures.append(f"a type pair without a law: exit {r.returncode}, output {(r.stdout + r.stderr)[-400:]}")
    if failures:
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print(f"OK: pair_style tamp and fix tamp/wall reproduce tamp's contact curves for all {len(CASES)} laws")


if __name__ == "__main__":
    main()
