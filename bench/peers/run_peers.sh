#!/usr/bin/env bash
# Side-by-side timing of tamp, LIGGGHTS and LAMMPS on the reference die-compaction benchmark of
# shared/peers, on this machine, in one sitting. Installs liggghts, lammps and openmpi from Debian
# if missing, makes the settled packings (settled once by LIGGGHTS, shared by all three codes),
# then runs the codes alternately REPEATS times and prints a table.
# Usage: bench/peers/run_peers.sh [N...]          (default N: 10000)
# Env:   PEERS=path/to/shared/peers  WORK=bench_work  REPEATS=2  RANKS="1 2"  CODES="tamp liggghts lammps"
#        STEPS=10000 (timed compaction steps; fewer for a large N, e.g. STEPS=2000 for 200000)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
P=${PEERS:-$root/../shared/peers}
WORK=${WORK:-$root/bench_work}
REPEATS=${REPEATS:-2}
RANKS=${RANKS:-"1 2"}
CODES=${CODES:-"tamp liggghts lammps"}
STEPS=${STEPS:-10000}
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000)

need=()
command -v liggghts > /dev/null || need+=(liggghts)
command -v lmp > /dev/null || need+=(lammps)
command -v mpirun > /dev/null || need+=(openmpi-bin)
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}"
fi
[ -x "$root/build/release/tamp" ] || "$root/scripts/build.sh" release

mkdir -p "$WORK/settle" "$WORK/pack" "$WORK/runs"
cd "$WORK"
radius() { python3 -c "print(0.01 * ($1 / 10000.0) ** (1.0 / 3.0))"; }
tag() { echo "$(($1 / 1000))k"; }

for n in "${sizes[@]}"; do
  t=$(tag "$n")
  if [ ! -f "pack/pack_$t.data" ]; then
    echo "== settling $n particles with LIGGGHTS (2 ranks, once)"
    python3 "$P/gen_loose.py" "$n" "loose_$t.data" 0.30
    (cd settle && mpirun --allow-run-as-root -np 2 liggghts -in "$P/in.liggghts_settle" \
      -var loose "../loose_$t.data" -var Rdie "$(radius "$n")" -var out "settled_$t.dump" \
      -log "log.settle_$t" > /dev/null)
    python3 "$P/dump2pack.py" "settle/settled_$t.dump" "$n" "pack/pack_$t"
  fi
done

results="$WORK/results.txt"
: > "$results"
for rep in $(seq 1 "$REPEATS"); do
  for n in "${sizes[@]}"; do
    t=$(tag "$n")
    for np in $RANKS; do
      for code in $CODES; do
        case $code in
          tamp)
            line=$(OMP_PROC_BIND=true "$root/build/release/tamp" bench --pack "$WORK/pack/pack_$t" --threads "$np" --steps "$STEPS" | grep RESULT)
            psps=$(sed -E 's/.*psps=([^ ]+).*/\1/' <<< "$line")
            mem=$(sed -E 's/.*peak_bytes=([^ ]+).*/\1/' <<< "$line")
            ;;
          liggghts | lammps)
            line=$(RUNDIR="$WORK/runs" "$P/run_compaction.sh" "$code" "$WORK/pack/pack_$t" "$np" "${code}_${t}_np${np}_r${rep}" "$STEPS" | grep '^RESULT' | tail -1)
            log="$WORK/runs/log.${code}_${t}_np${np}_r${rep}"
            loop=$(grep "^Loop time" "$log" | tail -1 | awk '{print $4}')
            psps=$(python3 -c "print($n * $STEPS / $loop)")
            mem=0
            ;;
        esac
        force=$(sed -E 's/.*Fpunch_N=([^ ]+).*/\1/' <<< "$line")
        contacts=$(sed -E 's/.*contacts=([^ ]+).*/\1/' <<< "$line")
        printf '%s %s %s %s %s %s %s\n' "$code" "$n" "$np" "$psps" "$force" "$contacts" "$mem" | tee -a "$results"
      done
    done
  done
done

echo
python3 - "$results" <<'PY'
import sys, collections
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
best = collections.defaultdict(list)
for code, n, np, psps, f, c, mem in rows:
    best[(int(n), int(np), code)].append((float(psps), float(f), int(float(c)), int(mem)))
print(f"{'N':>8} {'thr/ranks':>9} {'code':>9} {'particle-steps/s':>17} {'x LIGGGHTS':>10} {'punch force N':>14} {'contacts':>9} {'peak B/particle':>15}")
for (n, np, code) in sorted(best):
    v = best[(n, np, code)]
    psps = max(x[0] for x in v)
    ref = best.get((n, np, "liggghts"))
    ratio = psps / max(x[0] for x in ref) if ref else float("nan")
    mem = f"{v[-1][3] / n:.0f}" if v[-1][3] else "-"
    print(f"{n:>8} {np:>9} {code:>9} {psps:>17.3e} {ratio:>10.2f} {v[-1][1]:>14.4g} {v[-1][2]:>9} {mem:>15}")
print("(best of the repeats; forces and contacts of the last repeat)")
PY
