#!/usr/bin/env bash
# LAMMPS + pair_style tamp against tamp's own engine, on the same die press (docs/lammps.md):
# the settled packing of the reference benchmark (bench/peers/run_peers.sh writes it, e.g.
# bench_work/pack/pack_10k.data), Hertz-Mindlin, pressed at 50 mm/s for STEPS steps. tamp runs on
# 1 and 2 threads, LAMMPS (Debian's, through tamp_lammps) on 1 and 2 MPI ranks, alternately,
# REPEATS times; each prints particle-steps per second and the punch force at the end.
#   bench/lammps/run_plugin_bench.sh bench_work/pack/pack_10k.data [STEPS] [REPEATS]
# Needs build/release/tamp and build/lammps/lammps/tamp_lammps (scripts/build.sh release, lammps).
set -euo pipefail
cd "$(dirname "$0")/../.."
pack=$(realpath "$1")
steps=${2:-3000}
repeats=${3:-2}
work=bench_work/plugin_bench
mkdir -p "$work"
tamp=build/release/tamp
lmp=build/lammps/lammps/tamp_lammps
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_PROC_BIND=true

# The bed's top and the punch's target, STEPS steps of 2.5 us at 50 mm/s below it.
read -r top n < <(awk '/Atoms/ {a = 1; next} a && NF >= 7 {t = $7 + $3 / 2; if (t > m) m = t; n++}
                       END {printf "%.12g %d\n", m, n}' "$pack")
target=$(awk -v t="$top" -v s="$steps" 'BEGIN {printf "%.12g", t - s * 2.5e-6 * 0.05}')
cat > "$work/press.toml" <<CASE
# The reference benchmark's die and packing, pressed at 50 mm/s (bench/lammps/run_plugin_bench.sh).
[simulation]
seed = 1
time_step = "2.5 us"
skin = "0.1 mm"
[materials.powder]
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.3
[materials.steel]
density = 7850.0
youngs_modulus = 1.3e8
poisson_ratio = 0.3
[[contacts]]
pair = ["powder", "powder"]
normal = "hertz_mindlin"
restitution = 0.5
friction = 0.5
rolling_friction = 0.0
[[contacts]]
pair = ["powder", "steel"]
normal = "hertz_mindlin"
restitution = 0.5
friction = 0.5
rolling_friction = 0.0
[powder]
material = "powder"
packing_file = "$pack"
[die]
radius = "10 mm"
height = "40 mm"
material = "steel"
[[process]]
stage = "press"
velocity = "50 mm/s"
target_position = "$target m"
[output]
dir = "out"
every = "1 ms"
CASE
(cd "$work" && ../../$tamp export-lammps press.toml --out press.lmp --table lammps_table.csv > /dev/null)

for r in $(seq "$repeats"); do
  for t in 1 2; do
    s=$(date +%s.%N)
    $tamp run "$work/press.toml" --quiet --force --threads "$t" --output "$work/tamp_$t" > /dev/null
    e=$(date +%s.%N)
    f=$(tail -1 "$work/tamp_$t/timeseries.csv" | cut -d, -f4)
    awk -v n="$n" -v st="$steps" -v s="$s" -v e="$e" -v t="$t" -v f="$f" -v r="$r" \
      'BEGIN {printf "RESULT repeat=%d code=tamp threads=%d N=%d steps=%d seconds=%.3f psps=%.4g Fpunch_N=%s\n", r, t, n, st, e - s, n * st / (e - s), f}'
    s=$(date +%s.%N)
    (cd "$work" && OMP_NUM_THREADS=1 mpirun -np "$t" ../../$lmp -in press.lmp -log "log_$t.lammps" -screen none)
    e=$(date +%s.%N)
    f=$(tail -1 "$work/lammps_table.csv" | cut -d, -f4) # time,stage,z,upper force,lower force
    awk -v n="$n" -v st="$steps" -v s="$s" -v e="$e" -v t="$t" -v f="$f" -v r="$r" \
      'BEGIN {printf "RESULT repeat=%d code=lammps+tamp ranks=%d N=%d steps=%d seconds=%.3f psps=%.4g Fpunch_N=%s\n", r, t, n, st, e - s, n * st / (e - s), f}'
  done
done
