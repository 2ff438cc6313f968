#!/usr/bin/python3
# ctest: scene.timing_sum --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/scene-output/timing-sum
# labels: scene
"""Every part of a step is timed: the timings of summary.json (forces and
after-step work per effect, integration, constraints, guards, field,
sorting, output, the static solver and the stability limit where they
run) add up to the wall time of the time loop within 2 %, on the shipped
aggregation scenes (shortened). A property of the accounting, not of the
speed: both sides are the same run's.

usage: timing_sum.py --cello EXE --prms DIR --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prms", "output")
problems = testing.problems
for scene in ("aggregation-fixed.prm", "aggregation-diffusion.prm"):
    out = os.path.join(args.output, scene[:-4])
    subprocess.run([args.cello, os.path.join(args.prms, scene), "--quiet", "--output", out,
                    "--set", "Scene/End time=750", "--set", "Output/Postprocess="], check=True)
    summary = testing.read_summary(out)
    wall, parts = summary["wall time"], summary["timings"]
    gap = (wall - sum(parts.values())) / wall
    print(f"{scene}: wall {wall:.3f} s, parts {sum(parts.values()):.3f} s, "
          f"unaccounted {100 * gap:.2f} %")
    if not abs(gap) <= 0.02:
        problems.append(f"{scene}: the parts leave {100 * gap:.2f} % of the loop's wall time "
                        f"unaccounted: {parts}")
testing.finish("timing_sum")
