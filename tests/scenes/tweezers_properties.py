#!/usr/bin/python3
# ctest: scene.tweezers_properties_and_fit --cello @CELLO@
#   --prm @SOURCE@/prms/optical-tweezers.prm
#   --output @BINARY@/scene-output/tweezers_properties_and_fit
# labels: scene
"""The optical tweezers scene against properties, and `cello fit` against
a known answer (on a coarser sphere, to stay fast):

- at Fs = 0 the diameter is the sphere's, 2 R;
- pulling harder makes the cell longer along the traps and thinner across
  them (D strictly decreasing in Fs);
- over 0-10 pN, the linear regime of Hénon et al. 1999, D(Fs) departs from
  its straight-line fit by less than 3 % of the total change;
- data simulated at a stiffness k = 7 pN/µm (with ±1 nm added, after a
  comment line and a header) are fitted back to 7 within 1 %, and the
  fit's standard error is positive and covers the distance to 7 three
  times (the fit is told nothing but the data and the bracket [1, 50]);
  fitted to an observable that does not depend on k (the volume), it says
  the data do not determine k (exit 2).

usage: tweezers_properties.py --cello EXE --prm SCENE --output DIR
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "output")
coarse = ["--set", "Cells/Mesh=icosphere 2", "--set", "Output/VTK=false",
          "--set", "Output/Postprocess=", "--set", "Scene/End time=0.6"]


def diameter(force, stiffness=None):
    out = os.path.join(args.output, f"F{force}")
    command = [args.cello, args.prm, "--quiet", "--output", out,
               "--set", f"Load/Force={force},0,0", *coarse]
    if stiffness is not None:
        command += ["--set", f"Shape memory/Stiffness={stiffness}"]
    subprocess.run(command, check=True)
    o = testing.read_summary(out)["observables"]
    return o["transverse_diameter"], o["pulled_length"]


problems = testing.problems
forces = [0, 2.5, 5, 7.5, 10, 20, 40]
points = [diameter(f) for f in forces]
D = [p[0] for p in points]
L = [p[1] for p in points]
print("Fs:", forces)
print("D: ", [round(d, 5) for d in D])
print("L: ", [round(x, 5) for x in L])
if abs(D[0] - 6.0) > 1e-9:
    problems.append(f"D(0) = {D[0]} is not the diameter 6 µm")
if any(b >= a for a, b in zip(D, D[1:])):
    problems.append("D does not decrease strictly with Fs")
if any(b <= a for a, b in zip(L, L[1:])):
    problems.append("the traps do not move apart as Fs grows")
linear = [(f, d) for f, d in zip(forces, D) if f <= 10]
n = len(linear)
mf = sum(f for f, _ in linear) / n
md = sum(d for _, d in linear) / n
slope = sum((f - mf) * (d - md) for f, d in linear) / sum((f - mf) ** 2 for f, _ in linear)
worst = max(abs(d - (md + slope * (f - mf))) for f, d in linear)
change = abs(linear[-1][1] - linear[0][1])
print(f"linear regime: slope {slope:.5f} µm/pN, worst departure {worst:.2e} µm of {change:.3f}")
if worst > 0.03 * change:
    problems.append(f"D(Fs) is not linear over 0-10 pN ({worst:.3g} µm off)")

data = os.path.join(args.output, "synthetic.csv")
# A comment line, then a header; the points carry a known error of
# ±1 nm, so that the standard error of the fit has something to measure.
with open(data, "w") as f:
    f.write("# simulated at k = 7 pN/µm, with ±0.001 µm added\n")
    f.write("force_pN,diameter_um\n")
    for force, error in [(0, 0.0), (5, 0.001), (10, -0.001)]:
        f.write(f"{force},{diameter(force, 7)[0] + error!r}\n")
fit_dir = os.path.join(args.output, "fit")
subprocess.run([args.cello, "fit", args.prm, data, "--quiet", "--output", fit_dir,
                "--set", "Fit/Lower=1", "--set", "Fit/Upper=50", *coarse], check=True)
fit = json.load(open(os.path.join(fit_dir, "fit.json")))
print(f"fitted {fit['parameter']} = {fit['fitted value']:.5f} (rms {fit['rms residual']:.2e})")
if abs(fit["fitted value"] - 7) > 0.07:
    problems.append(f"the fit found {fit['fitted value']}, not 7")
# The standard error from the residuals: positive, and the true value
# within three of it (the data were made at k = 7).
se = fit["standard error"]
print(f"standard error {se:.3g}")
if not (0 < se < 0.05 * 7) or abs(fit["fitted value"] - 7) > 3 * se:
    problems.append(f"standard error {se} does not cover |{fit['fitted value']} - 7|")
if not fit.get("determined"):
    problems.append("the fit says the data do not determine k, which they do")

# Data that cannot see the parameter: the cell's volume (held by the
# incompressibility) does not depend on k. The fit must say so (exit 2,
# fit.json "determined": false), not return a value with a huge error bar.
blind_dir = os.path.join(args.output, "fit-blind")
blind = subprocess.run([args.cello, "fit", args.prm, data, "--quiet", "--output", blind_dir,
                        "--set", "Fit/Lower=1", "--set", "Fit/Upper=50",
                        "--set", "Fit/Observable=total_volume", *coarse],
                       capture_output=True, text=True)
verdict = json.load(open(os.path.join(blind_dir, "fit.json")))
if blind.returncode != 2 or verdict.get("determined") is not False or \
        "does not depend on it" not in blind.stderr:
    problems.append(f"a fit the data cannot determine: exit {blind.returncode}, "
                    f"determined {verdict.get('determined')}: {blind.stderr.strip()}")
print(f"a blind observable: exit {blind.returncode}: {blind.stderr.strip()}")
testing.finish()
