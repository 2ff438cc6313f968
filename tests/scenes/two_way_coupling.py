#!/usr/bin/python3
# ctest: scene.two_way_coupling --cello @CELLO@ --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/scene-output/two_way_coupling
# labels: scene
"""Two-way coupling: cells secrete into the diffusion field through their
footprint. Four icosahedral cells rest still (no effects) with their two
lowest nodes 0.05 µm above the substrate, in the zero-flux square with the
clump source Q = 1 and decay λ = 0.1; implicit Euler, dt = 1 s, 100 steps.
With zero flux the amount obeys the scheme's scalar recurrence
m⁺ = (m + dt S)/(1 + λ dt) whatever the mesh, so:

- one-way: S = Q, to 1e-10 (relative);
- two-way: S = Q + 4 q with q = Coupling/Secretion rate, to 1e-10, and
  field_secretion_rate = 4 q;
- cells lifted 5 µm above the footprint height have no footprint and
  release nothing: the one-way amount;
- Secretion smoothing (a disc of 40 µm instead of point sources) releases
  the same amount (the two-way recurrence, to 1e-10) and a flatter field;
- two-way coupling with the fixed central field is refused (exit 1, the
  entry named).

usage: two_way_coupling.py --cello EXE --prm SCENE --output DIR
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "output")
Q, q, decay, dt, steps = 1.0, 0.03, 0.1, 1.0, 100
base = ["Cells/Number of cells=4", "Scene/Effects=", "Scene/Integrator=overdamped",
        "Medium/Drag coefficient=1", "Field/Diffusion/Time scheme=implicit Euler",
        "Scene/End time=100", "Scene/Time step=1", "Output/VTK=false",
        f"Coupling/Secretion rate={q}"]


def run(name, settings, check=True):
    command = [args.cello, args.prm, "--quiet", "--output", os.path.join(args.output, name),
               *testing.sets(base + settings)]
    result = testing.run(command, check=check)
    if not check:
        return result
    return testing.read_summary(os.path.join(args.output, name))["observables"]


def recurrence(source):
    m = 0.0
    for _ in range(steps):
        m = (m + dt * source) / (1 + decay * dt)
    return m


problems = testing.problems
one = run("one-way", ["Cells/Height=4.3"])
two = run("two-way", ["Cells/Height=4.3", "Coupling/Type=two-way"])
lifted = run("lifted", ["Cells/Height=10", "Coupling/Type=two-way"])
smoothed = run("smoothed", ["Cells/Height=4.3", "Coupling/Type=two-way",
                            "Field/Diffusion/Secretion smoothing=40"])
for name, o, source in [("one-way", one, Q), ("two-way", two, Q + 4 * q),
                        ("lifted", lifted, Q), ("smoothed", smoothed, Q + 4 * q)]:
    expected = recurrence(source)
    error = abs(o["field_total_amount"] - expected) / expected
    print(f"{name}: amount {o['field_total_amount']:.12g}, expected {expected:.12g} "
          f"(relative {error:.1e}), secretion {o['field_secretion_rate']:g}")
    if error > 1e-10:
        problems.append(f"{name}: the amount is off by {error:.1e} (relative)")
# Smoothing spreads the same amount over a disc: the field differs, the
# amount does not.
if not smoothed["field_max"] < two["field_max"]:
    problems.append("smoothed secretion is not flatter than the point sources")
if abs(two["field_secretion_rate"] - 4 * q) > 1e-14:
    problems.append(f"two-way: secretion rate {two['field_secretion_rate']} is not 4 q")
if lifted["field_secretion_rate"] != 0:
    problems.append("lifted cells secrete")
refused = run("refused", ["Cells/Height=4.3", "Coupling/Type=two-way",
                          "Field/Type=fixed central"], check=False)
if refused.returncode != 1 or "Coupling/Type" not in refused.stderr:
    problems.append(f"two-way with a fixed central field was not refused: "
                    f"{refused.returncode} {refused.stderr}")
testing.finish()
