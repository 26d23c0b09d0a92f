#!/usr/bin/env bash
# Throughput of dem/ against LAMMPS on the same settled bed, for the same number of steps,
# on 1 and 2 processes (dem/: OpenMP threads; Debian's LAMMPS: MPI ranks), measured in one
# run so that the machine's load weighs on both alike.
#   [BED=FILE] bench/lammps_vs_ours.sh [SCENE] [STEPS]
# SCENE defaults to a paper-preset steady scene (the paper's bed, U = 1 m/s, dt = t_c/25);
# its bed is BED, else SCENE with .bed, prepared if missing (minutes for the paper's bed).
# A 3D scene (scenes/bench3d.toml) runs on both engines from dem/'s bed too. The LAMMPS
# deck is the one `dem export-lammps` writes, force record included, cut to one timed run.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${ADDEDMASS:-build/release/app/addedmass}
scene=${1:-figures/runs/paper/b9cf1d5fc1034715/scene.toml}
steps=${2:-5000}
command -v lmp > /dev/null || { echo "lmp is not installed (apt-get install lammps)" >&2; exit 2; }
[[ "$steps" =~ ^[1-9][0-9]*$ ]] || { echo "STEPS: must be a positive integer" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bed="$work/bed.bed"
cp "$scene" "$work/scene.toml"
# A paper-preset scene finds its bed among the run cache's (named by fingerprint).
exported=0
if [ -n "${BED:-}" ]; then
  cp "$BED" "$work/scene.bed"
  "$exe" dem export-lammps "$work/scene.toml" --bed "$work/scene.bed" --out "$work/deck" > /dev/null
  exported=1
fi
for fp in "$(dirname "$scene")"/../beds/*.bed; do
  [ -f "$fp" ] && ((!exported)) || continue
  if "$exe" dem export-lammps "$work/scene.toml" --bed "$fp" --out "$work/deck" > /dev/null 2>&1; then
    cp "$fp" "$work/scene.bed"
    exported=1
    break
  fi
done
((exported)) || "$exe" dem export-lammps "$work/scene.toml" --out "$work/deck" > /dev/null
# Everything up to the record's first line, then a warm-up and the timed run.
sed '/^run  *0 post no/,$d' "$work/deck/in.addedmass" > "$work/deck/in.bench"
printf 'thermo 100000\nrun 200\nrun %s\n' "$steps" >> "$work/deck/in.bench"
printf '%-6s %22s %22s %8s\n' procs "dem/ grain-steps/s" "LAMMPS grain-steps/s" ratio
for p in 1 2; do
  ours=$("$exe" dem bench --scene "$work/scene.toml" --steps "$steps" --threads "$p" --json |
         python3 -c 'import json,sys; print(json.load(sys.stdin)["grain_steps_per_second"])')
  (cd "$work/deck" && mpirun --allow-run-as-root --oversubscribe -np "$p" lmp -in in.bench -log log.$p > out.$p 2>&1)
  theirs=$(grep "^Loop time" "$work/deck/log.$p" | tail -1 |
           awk '{print $(NF-1) * $(NF-4) / $4}')
  awk -v p="$p" -v a="$ours" -v b="$theirs" 'BEGIN { printf "%-6s %22.3e %22.3e %8.2f\n", p, a, b, a / b }'
done
