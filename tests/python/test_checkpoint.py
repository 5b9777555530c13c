#!/usr/bin/python3
"""Nothing lost: a run killed with SIGKILL in the middle of the press and resumed writes the same
timeseries.csv and summary.json (bar wall-clock figures) as an uninterrupted run; SIGINT stops
gracefully with a checkpoint; a damaged or foreign checkpoint is refused with a clear message; a
deliberately unstable case stops with a diagnostic instead of writing NaN.
Usage: test_checkpoint.py TAMP WORKDIR"""
import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

tamp, work = sys.argv[1], Path(sys.argv[2])
root = Path(__file__).resolve().parent.parent.parent
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
failures = []
passed = 0


def check(cond, what):
    global passed
    if cond:
        passed += 1
    else:
        failures.append(what)


def case_with(extra_sim="", extra_out="", name="case.toml"):
    text = (root / "tests" / "data" / "small_die.toml").read_text()
    text = text.replace('time_step = "auto"', 'time_step = "auto"\n' + extra_sim)
    text = text.replace('every = "0.2 ms"', 'every = "0.2 ms"\n' + extra_out)
    path = work / name
    path.write_text(text)
    return path


def run(*args, **kw):
    return subprocess.run([tamp, *args], capture_output=True, text=True, timeout=600, **kw)


def comparable_summary(path):
    s = json.loads(Path(path).read_text())
    for k in ("wall_clock_s", "particle_steps_per_second"):
        s.pop(k)
    s["threads"].pop("steps_on", None)  # timed, as the wall clock is (and this session's)
    return s


def start_and_signal(case, out, sig, stage):
    """Starts a run, waits until the time series has reached `stage` and a checkpoint exists
    (or just the stage, for SIGINT), then sends the signal."""
    p = subprocess.Popen([tamp, "run", str(case), "--output", str(out), "--force", "--quiet",
                          "--threads", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    series = out / "timeseries.csv"
    while time.time() < deadline:
        ready = series.exists() and f",{stage}," in series.read_text()
        if ready and (sig != signal.SIGKILL or (out / "checkpoint.bin").exists()):
            break
        if p.poll() is not None:
            break
        time.sleep(0.02)
    time.sleep(0.2)
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=120)
    return p.returncode, stderr


case = case_with(extra_out='checkpoint_every = "4 ms"')
ref = work / "reference"
r = run("run", str(case), "--output", str(ref), "--quiet", "--threads", "2")
check(r.returncode == 0, f"reference run failed: {r.stderr}")
check(not (ref / "checkpoint.bin").exists(), "a finished run leaves no checkpoint behind")

# SIGKILL in the middle of the press, then --resume.
killed = work / "killed"
rc, _ = start_and_signal(case, killed, signal.SIGKILL, "press")
check(rc == -signal.SIGKILL, f"the run was not killed (rc {rc})")
check((killed / "checkpoint.bin").exists(), "no checkpoint before the kill")
# A crash while writing a checkpoint leaves a partial temporary file: it must not matter.
(killed / "checkpoint.bin.tmp").write_bytes(b"half a checkpoint")
r = run("run", str(case), "--output", str(killed), "--resume", "--quiet", "--threads", "2")
check(r.returncode == 0, f"resume after SIGKILL failed: {r.stderr}")
check((killed / "timeseries.csv").read_bytes() == (ref / "timeseries.csv").read_bytes(),
      "timeseries.csv after kill + resume differs from the uninterrupted run")
check(comparable_summary(killed / "summary.json") == comparable_summary(ref / "summary.json"),
      "summary.json after kill + resume differs from the uninterrupted run")

# SIGINT stops gracefully with a checkpoint and a hint; resuming completes the same run.
stopped = work / "interrupted"
rc, err = start_and_signal(case, stopped, signal.SIGINT, "settle")
check(rc == 128 + signal.SIGINT, f"SIGINT: exit code {rc}")
check("--resume" in err and (stopped / "checkpoint.bin").exists(), f"SIGINT: no checkpoint/hint: {err}")
r = run("run", str(case), "--output", str(stopped), "--resume", "--quiet", "--threads", "2")
check(r.returncode == 0 and (stopped / "timeseries.csv").read_bytes() == (ref / "timeseries.csv").read_bytes(),
      f"resume after SIGINT differs or failed: {r.stderr}")

# The same through the stages after the press: killed while ejecting, resumed through relax and
# the diametral test (the platens' walls and the stage results are in the checkpoint).
compact = work / "compact.toml"
compact.write_text((root / "tests" / "data" / "small_compact.toml").read_text()
                   .replace('every = "0.05 ms"', 'every = "0.05 ms"\ncheckpoint_every = "10 ms"'))
compact_ref = work / "compact_reference"
r = run("run", str(compact), "--output", str(compact_ref), "--quiet", "--threads", "2")
check(r.returncode == 0, f"compact reference run failed: {r.stderr}")
compact_killed = work / "compact_killed"
rc, _ = start_and_signal(compact, compact_killed, signal.SIGKILL, "eject")
check(rc == -signal.SIGKILL, f"the compact run was not killed while ejecting (rc {rc})")
r = run("run", str(compact), "--output", str(compact_killed), "--resume", "--quiet", "--threads", "2")
check(r.returncode == 0, f"resume of the compact run failed: {r.stderr}")
check((compact_killed / "timeseries.csv").read_bytes() == (compact_ref / "timeseries.csv").read_bytes(),
      "compact: timeseries.csv after kill + resume differs from the uninterrupted run")
check(comparable_summary(compact_killed / "summary.json") == comparable_summary(compact_ref / "summary.json"),
      "compact: summary.json after kill + resume differs from the uninterrupted run")

# A damaged checkpoint, a changed case file, a missing checkpoint: refused, clearly.
damaged = work / "damaged"
rc, _ = start_and_signal(case, damaged, signal.SIGKILL, "press")
ck = damaged / "checkpoint.bin"
data = bytearray(ck.read_bytes())
data[len(data) // 2] ^= 0xFF
ck.write_bytes(bytes(data))
r = run("run", str(case), "--output", str(damaged), "--resume", "--quiet")
check(r.returncode == 3 and "damaged" in r.stderr, f"damaged checkpoint: rc {r.returncode}: {r.stderr}")
rc, _ = start_and_signal(case, damaged, signal.SIGKILL, "press")
other = case_with(extra_out='checkpoint_every = "5 ms"', name="edited.toml")
r = run("run", str(other), "--output", str(damaged), "--resume", "--quiet")
check(r.returncode == 3 and "changed" in r.stderr, f"edited case: rc {r.returncode}: {r.stderr}")
r = run("run", str(case), "--output", str(work / "nothing_here"), "--resume", "--quiet")
check(r.returncode == 3 and "no checkpoint" in r.stderr, f"missing checkpoint: {r.stderr}")

# A time step ten times too large: the run stops with a diagnostic, never writes NaN, and keeps
# a snapshot and a checkpoint of the failure for inspection.
unstable = case_with(extra_sim='unsafe_time_step = true', name="unstable.toml")
text = unstable.read_text().replace('time_step = "auto"', 'time_step = "24.5 us"')
unstable.write_text(text)
out = work / "unstable"
r = run("run", str(unstable), "--output", str(out), "--quiet")
check(r.returncode == 3, f"unstable case: exit code {r.returncode}")
for word in ("instability", "particle", "time step", "Likely causes"):
    check(word in r.stderr, f"unstable case: the diagnostic lacks '{word}': {r.stderr}")
series = (out / "timeseries.csv").read_text().lower()
check("nan" not in series and "inf" not in series, "unstable case: NaN or inf written")
check((out / "particles_failed.vtp").exists() and (out / "checkpoint_failed.bin").exists(),
      "unstable case: no failure snapshot/checkpoint")

for f in failures:
    print("FAIL", f)
print(f"{passed} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
