#!/usr/bin/python3
# ctest: scene.static_solver --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/scene-output/static-solver
# labels: scene
"""The quasi-static solver (Scene/Integrator = static) against the
overdamped relaxation of the same scene: the red cell of
prms/rbc-stretching.prm (the icosphere of level 2, so that it is quick)
pulled by 50 pN, relaxed overdamped for 6 s (its extent then moves by
less than 1e-6 µm a second) and solved statically in one load step and in
four. The end states must agree to 2e-4 of the axial extent and 1e-3 of
the transverse diameter; the static one, a minimiser, must not have a
higher potential energy (shear + bending − F × pulled length) than the
overdamped one, to 1e-6. (The two runs end in neighbouring equilibria
whose transverse diameters differ by 3 nm, 5e-4, with potential energies
2e-7 apart, the static one lower: the dimpled shape has a soft mode, and FIRE's inertia and the
overdamped flow take different paths.) The static solve must cost fewer
node-steps (both counted in summary.json, deterministic): the reason it
exists.

usage: static_solver.py --cello EXE --prms DIR --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prms", "output")
prm = os.path.join(args.prms, "rbc-stretching.prm")
common = ["Cells/Mesh=red cell 2", "Load/Force=50, 0, 0", "Output/VTK=false",
          "Output/Postprocess=", "Membrane shear/Shear modulus=2.91"]


def run(name, sets):
    out = os.path.join(args.output, name)
    command = [args.cello, prm, "--quiet", "--output", out, *testing.sets(common + sets)]
    subprocess.run(command, check=True)
    rows = testing.read_statistics(out)
    summary = testing.read_summary(out)
    return rows, summary


problems = testing.problems
rows, overdamped = run("overdamped", [])
end = rows[-1]
before = [r for r in rows if float(r["time"]) <= float(end["time"]) - 1 + 1e-9][-1]
drift = abs(float(end["axial_extent"]) - float(before["axial_extent"]))
print(f"overdamped: axial {end['axial_extent']}, transverse {end['transverse_diameter']}, "
      f"drift over the last second {drift:.2e} µm, "
      f"{overdamped['work']['node-steps']:.3g} node-steps")
if drift > 1e-6:
    problems.append(f"the overdamped reference is not at rest (drift {drift:.2e} µm)")
for steps in (1, 4):
    srows, static = run(f"static-{steps}", [
        "Scene/Integrator=static", "Scene/Time step control=refuse",
        f"Scene/End time={steps}", "Scene/Time step=1", "Scene/Output interval=1",
        f"Load/Ramp time={steps}"])
    last = srows[-1]
    for column, tolerance in (("axial_extent", 2e-4), ("transverse_diameter", 1e-3)):
        a, b = float(last[column]), float(end[column])
        print(f"static, {steps} load step(s): {column} {a:.6f} against {b:.6f} "
              f"({abs(a - b) / b:.1e})")
        if abs(a - b) > tolerance * b:
            problems.append(f"static ({steps} steps) {column} {a} differs from {b}")
    potential = {}
    for name, row in (("static", last), ("overdamped", end)):
        potential[name] = (float(row["membrane_shear_energy"]) +
                           float(row["membrane_bending_energy"]) -
                           50 * float(row["pulled_length"]))
    print(f"static, {steps} load step(s): potential energy {potential['static']:.8g} "
          f"against {potential['overdamped']:.8g} pN·µm")
    if potential["static"] > potential["overdamped"] + 1e-6 * abs(potential["overdamped"]):
        problems.append(f"static ({steps} steps) ends at a higher potential energy")
    work = static["work"]["node-steps"]
    print(f"static, {steps} load step(s): {work:.3g} node-steps, "
          f"{last['static_iterations_per_step']} iterations a load step")
    if not work < overdamped["work"]["node-steps"]:
        problems.append(f"static ({steps} steps) cost {work:.3g} node-steps, not fewer than "
                        f"the overdamped run's {overdamped['work']['node-steps']:.3g}")
testing.finish()
