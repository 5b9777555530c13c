#!/usr/bin/python3
"""Broken case files: `tamp check` and `tamp run` exit with code 2 and a message that names the
file, the line and the key, and never crash. Each file in tests/data/bad starts with
'# expect: KEY | FRAGMENT'. Usage: test_cli_errors.py TAMP WORKDIR"""
import re
import subprocess
import sys
from pathlib import Path

tamp, work = sys.argv[1], Path(sys.argv[2])
work.mkdir(parents=True, exist_ok=True)
bad_dir = Path(__file__).resolve().parent.parent / "data" / "bad"
# Each file gets a run with a signal-free exit; a crash (negative return code) fails.
failures = []
checked = 0


def run(*args):
    return subprocess.run([tamp, *args], capture_output=True, text=True, timeout=120)


for case in sorted(bad_dir.glob("*.toml")):
    text = case.read_text()
    m = re.match(r"# expect: (.*?) \| (.*)\n", text)
    key, fragment = (m.group(1).strip(), m.group(2).strip()) if m else ("", "empty")
    f = re.search(r"^# expect-file: (\S+?)(?::(\d+))?$", text, re.M)
    other_file = (str(case.parent / f.group(1)), f.group(2)) if f else None
    for command in (["check", str(case)], ["run", str(case), "--output", str(work / case.stem)]):
        r = run(*command)
        checked += 1
        msg = r.stderr
        problems = []
        if r.returncode != 2:
            problems.append(f"exit code {r.returncode}, expected 2")
        if str(case) not in msg:
            problems.append("the message does not name the file")
        if key and f"'{key}'" not in msg:
            problems.append(f"the message does not name the key '{key}'")
        if fragment not in msg:
            problems.append(f"the message lacks '{fragment}'")
        if key and not re.search(re.escape(str(case)) + r":\d+[:)]", msg):
            problems.append("the message gives no line number")
        if other_file and other_file[0] not in msg:
            problems.append(f"the message does not name the file {other_file[0]}")
        if other_file and other_file[1] and f"{other_file[0]}:{other_file[1]}:" not in msg:
            problems.append(f"the message does not give line {other_file[1]} of {other_file[0]}")
        if (work / case.stem / "timeseries.csv").exists():
            problems.append("a run started despite the bad input")
        if problems:
            failures.append(f"{case.name} ({command[0]}): {'; '.join(problems)}\n  stderr: {msg.strip()}")

r = run("run", "/nonexistent/case.toml")
checked += 1
if r.returncode != 2 or "cannot open" not in r.stderr:
    failures.append(f"missing case file: exit {r.returncode}, stderr {r.stderr.strip()}")

# `tamp export-lammps` of a case without a [contact_test], and of a collision test: a clear
# refusal (an error exit, no crash), no deck.
r = run("export-lammps", str(bad_dir.parent / "small_die.toml"), "--contact-test", "--out", str(work / "no.lmp"))
checked += 1
if r.returncode <= 0 or "[contact_test]" not in r.stderr or (work / "no.lmp").exists():
    failures.append(f"export-lammps without a contact test: exit {r.returncode}, stderr {r.stderr.strip()}")
collision_case = work / "collision_contact.toml"
collision_case.write_text((bad_dir.parent / "small_die.toml").read_text() +
                          '\n[contact_test]\npair = ["powder", "steel"]\ngeometry = "sphere-wall"\n'
                          'collision = { speed = "0.1 m/s" }\n')
r = run("export-lammps", str(collision_case), "--contact-test", "--out", str(work / "collision.lmp"))
checked += 1
if r.returncode <= 0 or "collision" not in r.stderr or (work / "collision.lmp").exists():
    failures.append(f"export-lammps of a collision test: exit {r.returncode}, stderr {r.stderr.strip()}")
# A die case that fills its die exports as it is: tamp runs the fill and settle next to the deck
# and the deck reads the packing they leave ...
r = run("export-lammps", str(bad_dir.parent / "small_die.toml"), "--out", str(work / "die.lmp"))
checked += 1
packing = work / "die_fill" / "packing.data"
if (r.returncode != 0 or not packing.exists() or
        f"read_data {packing}" not in (work / "die.lmp").read_text()):
    failures.append(f"export-lammps of a case that fills its die: exit {r.returncode}, stderr {r.stderr.strip()}")
# ... and a stage the deck cannot run is refused by name before anything runs.
eject_case = work / "eject.toml"
eject_case.write_text((bad_dir.parent / "small_die.toml").read_text().replace(
    "[output]", '[[process]]\nstage = "eject"\nvelocity = "10 mm/s"\n'
                '[[process]]\nstage = "diametral"\nvelocity = "20 mm/s"\n\n[output]'))
r = run("export-lammps", str(eject_case), "--out", str(work / "eject.lmp"))
checked += 1
if (r.returncode <= 0 or "(diametral, line" not in r.stderr or (work / "eject.lmp").exists() or
        (work / "eject_fill").exists()):
    failures.append(f"export-lammps of a case with a diametral test: exit {r.returncode}, stderr {r.stderr.strip()}")

# `tamp bench`: one of --pack and --case; a broken case is reported as by `tamp run`; a small case
# is timed stage by stage.
r = run("bench")
checked += 1
if r.returncode == 0 or "--pack" not in r.stderr or "--case" not in r.stderr:
    failures.append(f"bench without a benchmark: exit {r.returncode}, stderr {r.stderr.strip()}")
some_bad = sorted(bad_dir.glob("*.toml"))[0]
r = run("bench", "--case", str(some_bad))
checked += 1
if r.returncode != 2 or str(some_bad) not in r.stderr:
    failures.append(f"bench of a broken case: exit {r.returncode}, stderr {r.stderr.strip()}")
small = bad_dir.parent / "small_die.toml"
r = run("bench", "--case", str(small), "--set", "powder.count=150", "--set",
        "process[2].target_pressure=\"0.05 MPa\"", "--set", "process[3].duration=\"0.2 ms\"")
checked += 1
# (steps, particle-steps/s, contacts, neighbour-list builds, cell searches) of each stage
stages = {m.group(1): (int(m.group(2)), float(m.group(5)), float(m.group(6)), int(m.group(3)),
                       int(m.group(4)))
          for m in re.finditer(r"stage=(\w+) N=150 threads=1 steps=(\d+) rebuilds=(\d+) "
                               r"cell_searches=(\d+) seconds=\S+ psps=(\S+) contacts=(\S+)",
                               r.stdout)}
if r.returncode != 0 or set(stages) != {"fill", "settle", "press", "hold", "release"} or \
        any(stages[s][0] <= 0 or stages[s][1] <= 0 or stages[s][2] <= 0
            for s in ("settle", "press", "hold")) or \
        sum(stages[s][3] for s in stages) <= 0 or stages["press"][3] > stages["press"][0] or \
        any(stages[s][4] > stages[s][3] for s in stages):
    failures.append(f"bench of a small case: exit {r.returncode}, stages {stages}, "
                    f"stderr {r.stderr.strip()}")

for f in failures:
    print("FAIL", f)
print(f"{checked - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
