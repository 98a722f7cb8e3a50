#!/usr/bin/env bash
# ovallab against LAMMPS on the same disk packing and the same first loading: 2048 disks (the
# paper_disks scene on a 32 x 64 grid) prepared frictionless at 100 kPa by ovallab, written as
# a LAMMPS data file (positions, diameters, masses, velocities); then both codes shear it with
# friction 0.5, no damping, y shortened 2e-7 per step, x held at 100 kPa, for 25 000 steps
# (eps_1 = 0.5 %). LAMMPS runs on 1 and 2 MPI ranks with `fix deform ... remap x` (the two
# give the noise floor: a chaotic system computed in another order), and on 1 rank with
# `remap v` and the affine velocity profile given to the grains. Writes OUT/first_loading.csv
# (code, step, eps_1, q/p, Z, e) and prints the largest differences.
#   apt-get install -y lammps ; bash bench/lammps/first_loading.sh OUT [BIN]
set -euo pipefail
out=${1:?give an output directory}
bin=${2:-build/app/ovallab}
cd "$(dirname "$0")/../.."
command -v lmp >/dev/null || { echo "LAMMPS is missing: apt-get install -y lammps" >&2; exit 2; }
mkdir -p "$out"
run=$out/ovallab
rm -rf "$run"
# the packing and ovallab's own first loading (the whole first cycle; the loading is compared)
"$bin" run assets/scenes/paper_disks.toml --out "$run" --quiet --no-frames --no-figures \
  --set sample.columns=${COLUMNS:-32} --set sample.rows=${ROWS:-64} --set stage.2.damping_coefficient=0 --set stage.2.cycles=1 \
  --set output.vtk=false --set threads=2
/usr/bin/python3 - "$run" "$out" <<'PY'
import json, math, os, sys, csv
run, out = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(os.path.join(run, "series.csv"))))
prep_end = max(int(r["step"]) for r in rows if r["stage"] == "0")
snap = os.path.join(run, "snapshots", str(prep_end))
cell = json.load(open(os.path.join(snap, "cell.json")))
H = cell["H_m"]
rho, t = cell["material"]["density_kg_m3"], cell["material"]["thickness_m"]
parts = list(csv.DictReader(open(os.path.join(snap, "particles.csv"))))
with open(os.path.join(out, "disks.data"), "w") as f:
    f.write("ovallab: %d disks prepared at 100 kPa (step %d)\n\n%d atoms\n1 atom types\n\n" % (len(parts), prep_end, len(parts)))
    f.write("0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n" % (H[0][0], H[1][1]))
    solid = 0.0
    for p in parts:
        r = float(p["a"]); m = rho * t * math.pi * r * r; solid += math.pi * r * r
        # LAMMPS takes a sphere's mass even in 2d: the density that gives ovallab's disk mass
        f.write("%d 1 %.17g %.17g %s %s 0\n" % (int(p["id"]) + 1, 2 * r, m / (4 / 3 * math.pi * r ** 3), p["x"], p["y"]))
    f.write("\nVelocities\n\n")
    for p in parts:
        f.write("%d %s %s 0 0 0 %s\n" % (int(p["id"]) + 1, p["vx"], p["vy"], p["omega"]))
mean_r = sum(float(p["a"]) for p in parts) / len(parts)
json.dump({"solid_area": solid, "skin": 0.3 * mean_r, "prep_end": prep_end, "ly0": H[1][1]},
          open(os.path.join(out, "packing.json"), "w"))
PY
skin=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/packing.json'))['skin'])")
lammps() {  # name ranks remap
  mpirun --allow-run-as-root --oversubscribe -np "$2" lmp -in bench/lammps/in.disk_loading -var data "$out/disks.data" \
    -var steps ${STEPS:-25000} -var skin "$skin" -var remap "$3" -log "$out/$1.log" -screen none
}
# remap v carries the affine field in the velocities: give the grains its profile first
sed 's/^run .*/velocity all ramp vy 0 -0.2 y 0 ${ly0} sum yes units box\nrun ${steps}/' bench/lammps/in.disk_loading > "$out/in.remap_v"
lammps lammps_x_1rank 1 x
lammps lammps_x_2ranks 2 x
ly0=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/packing.json'))['ly0'])")
mpirun --allow-run-as-root -np 1 lmp -in "$out/in.remap_v" -var data "$out/disks.data" -var steps ${STEPS:-25000} -var skin "$skin" \
  -var remap v -var ly0 "$ly0" -log "$out/lammps_v_1rank.log" -screen none
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
pk = json.load(open(os.path.join(out, "packing.json")))
curves = {}
rows = list(csv.DictReader(open(os.path.join(out, "ovallab", "series.csv"))))
curves["ovallab"] = [(int(r["step"]) - pk["prep_end"], float(r["eps_1"]), float(r["q_over_p"]), float(r["Z"]), float(r["void_ratio"]))
                     for r in rows if r["stage"] == "1" and r["phase"] == "loading" and r["cycle"] == "1"]
for name in ("lammps_x_1rank", "lammps_x_2ranks", "lammps_v_1rank"):
    pts, on = [], False
    for line in open(os.path.join(out, name + ".log")):
        w = line.split()
        if w[:2] == ["Step", "Lx"]: on = True; continue
        if on and w and w[0] == "Loop": break
        if on and len(w) == 6:
            step, lx, ly, pxx, pyy, z = map(float, w)
            p, q = 0.5 * (pxx + pyy), 0.5 * (pyy - pxx)
            e = (lx * ly - pk["solid_area"]) / pk["solid_area"]
            pts.append((int(step), math.log(pk["ly0"] / ly), q / p, z, e))
    curves[name] = pts
with open(os.path.join(out, "first_loading.csv"), "w") as f:
    f.write("code,step,eps_1,q_over_p,Z,void_ratio\n")
    for k, pts in curves.items():
        for s in pts: f.write("%s,%d,%.8g,%.6g,%.6g,%.8g\n" % ((k,) + s))
def at(pts, eps):  # linear in eps_1
    for a, b in zip(pts, pts[1:]):
        if (a[1] - eps) * (b[1] - eps) <= 0 and b[1] != a[1]:
            t = (eps - a[1]) / (b[1] - a[1]); return [a[i] + t * (b[i] - a[i]) for i in range(5)]
    return None
ref = curves["lammps_x_1rank"]
for name in ("lammps_x_2ranks", "lammps_v_1rank", "ovallab"):
    d = [0, 0, 0]
    for s in ref[1:]:
        o = at(curves[name], s[1])
        if o: d = [max(d[0], abs(o[2] - s[2])), max(d[1], abs(o[3] - s[3])), max(d[2], abs(o[4] - s[4]))]
    print("%-16s against lammps_x_1rank over the first loading: max |d q/p| %.4f, max |d Z| %.3f, max |d e| %.5f" % (name, *d))
PY
