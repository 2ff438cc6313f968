#!/usr/bin/python3
# ctest: scene.field_positivity_and_balance --cello @CELLO@
#   --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/scene-output/field_positivity_and_balance
# labels: scene
"""Two discrete properties of the diffusion field:

- zero-flux mass balance, every step: with m = ∫ c (through the mass
  matrix), implicit Euler gives m⁺ − m = dt (Q − λ m⁺), Crank-Nicolson
  m⁺ − m = dt (Q − λ (m⁺ + m)/2) and BDF2 3/2 m⁺ − 2 m + 1/2 m⁻ =
  dt (Q − λ m⁺), each to 1e-10 of m (CN and BDF2 from their second step;
  the first is implicit Euler);
- positivity: from a discontinuous (box) state with implicit Euler and
  D dt/h² ≈ 0.016, lumped mass keeps min c >= −1e-12 max c, while the
  consistent mass matrix undershoots (min c < −1e-3 max c: the check can
  fail).

usage: field_positivity_and_balance.py --cello EXE --prm SCENE --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "output")
problems = testing.problems


def run(name, settings):
    out = os.path.join(args.output, name)
    command = [args.cello, args.prm, "--quiet", "--output", out, "--set", "Output/VTK=false",
               *testing.sets(settings)]
    subprocess.run(command, check=True)
    return testing.read_statistics(out)


Q, decay, dt = 1.0, 0.1, 0.5
for scheme in ["implicit Euler", "Crank-Nicolson", "BDF2"]:
    rows = run(scheme.replace(" ", "_"), [f"Field/Diffusion/Time scheme={scheme}",
                                          "Field/Diffusion/Refinement=6",
                                          "Field/Source radius=20",
                                          "Scene/End time=5", f"Scene/Time step={dt}",
                                          f"Scene/Output interval={dt}"])
    m = [float(r["field_total_amount"]) for r in rows]
    worst = 0
    for k in range(1, len(m)):
        if scheme == "implicit Euler" or k == 1:
            if scheme != "implicit Euler":
                continue  # the first step of CN / BDF2 is not of their form
            residual = m[k] - m[k - 1] - dt * (Q - decay * m[k])
        elif scheme == "Crank-Nicolson":
            residual = m[k] - m[k - 1] - dt * (Q - decay * 0.5 * (m[k] + m[k - 1]))
        else:
            residual = 1.5 * m[k] - 2 * m[k - 1] + 0.5 * m[k - 2] - dt * (Q - decay * m[k])
        worst = max(worst, abs(residual) / m[k])
    print(f"{scheme}: worst relative mass-balance residual per step {worst:.2e}")
    if worst > 1e-10:
        problems.append(f"{scheme}: mass balance off by {worst:.2e}")

for lumped in ["true", "false"]:
    rows = run(f"box-lumped-{lumped}", ["Field/Diffusion/Initial condition=box",
                                        "Field/Source rate=0",
                                        "Field/Diffusion/Time scheme=implicit Euler",
                                        f"Field/Diffusion/Lumped mass={lumped}",
                                        "Scene/End time=0.005", "Scene/Time step=0.001",
                                        "Scene/Output interval=0.001"])
    lowest = min(float(r["field_min"]) / float(r["field_max"]) for r in rows)
    print(f"lumped mass {lumped}: lowest min c / max c = {lowest:.3g}")
    if lumped == "true" and lowest < -1e-12:
        problems.append(f"lumped mass went negative ({lowest:.3g})")
    if lumped == "false" and not lowest < -1e-3:
        problems.append("the consistent mass did not undershoot: the positivity check "
                        "could not tell lumping apart")
testing.finish()
