#!/usr/bin/python3
# ctest: scene.memory_estimate --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/scene-output/memory-estimate
# labels: scene
"""The memory estimate made before anything is allocated (summary.json
"estimate") against the peak resident set size the run reached
("peak memory bytes"), for every shipped scene and for two large ones
where the per-node and per-DoF parts dominate (10,000 aggregation cells;
the field on a 512² mesh): within a factor 1.5 either way, and for the
two large ones the modelled part alone (the estimate above the program as
loaded, against the growth measured above it) too. The shipped
scenes run to their first output only (End time = 0): their set-up is
what allocates.

usage: memory_estimate.py --cello EXE --prms DIR --output DIR [--table FILE]
                          [--full]

--full runs the shipped scenes to their End time (the growth of a long
run: statistics, links, field samples), for doc/stability.md.

--table writes the Markdown table of doc/stability.md.
"""
import glob
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prms", "output")
parser.add_argument("--table")
parser.add_argument("--full", action="store_true",
                    help="run the shipped scenes to their End time (about 1 min)")
args = parser.parse_args()

cases = [(os.path.basename(p) + (", to its End time" if args.full else ""), p,
          [] if args.full else ["Scene/End time=0"])
         for p in sorted(glob.glob(os.path.join(args.prms, "*.prm")))]
cases += [("aggregation-fixed.prm, 10,000 cells, 10 steps",
           os.path.join(args.prms, "aggregation-fixed.prm"),
           ["Cells/Number of cells=10000", "Cells/Scatter radii=40, 1150",
            "Scene/End time=0.2", "Coupling/Splitting=Lie",
            "Coupling/Cell steps per field step=1"]),
          ("field-point-source.prm, Q1 on 512², 2 steps",
           os.path.join(args.prms, "field-point-source.prm"),
           ["Field/Diffusion/Refinement=9", "Scene/End time=2"])]

problems, rows = testing.problems, []
for i, (name, prm, sets) in enumerate(cases):
    out = os.path.join(args.output, f"case-{i:02d}")
    command = [args.cello, prm, "--quiet", "--output", out, "--set", "Output/VTK=false",
               "--set", "Output/Postprocess=", *testing.sets(sets)]
    subprocess.run(command, check=True)
    summary = testing.read_summary(out)
    estimate = summary["estimate"]["peak memory bytes"]
    measured = summary["peak memory bytes"]
    ratio = measured / estimate
    program = summary["estimate"]["program bytes"]
    rows.append((name, summary["nodes"], summary["estimate"]["field DoFs"], estimate,
                 measured, ratio, estimate - program, measured - program))
    print(f"{name}: estimate {estimate / 1e6:.1f} MB, measured {measured / 1e6:.1f} MB, "
          f"ratio {ratio:.3f}")
    if not 1 / 1.5 <= ratio <= 1.5:
        problems.append(f"{name}: measured peak {measured / 1e6:.1f} MB is {ratio:.2f} × "
                        f"the estimate {estimate / 1e6:.1f} MB")

    # Where the modelled part (per node, DoF, sample) is large enough to
    # be told from the program's own noise, it must hold on its own too.
    modelled, grown = estimate - program, measured - program
    if modelled > 50e6 and not 1 / 1.5 <= grown / modelled <= 1.5:
        problems.append(f"{name}: grew {grown / 1e6:.1f} MB above the program, "
                        f"{grown / modelled:.2f} × the modelled {modelled / 1e6:.1f} MB")

if args.table:
    lines = ["| scene | nodes | field DoFs | estimate | measured peak RSS | measured ÷ estimate "
             "| modelled part (above the program as loaded) | measured above it |",
             "|---|---|---|---|---|---|---|---|"]
    for name, nodes, dofs, estimate, measured, ratio, modelled, grown in rows:
        lines.append(f"| {name} | {nodes:,} | {dofs:,.0f} | {estimate / 1e6:.0f} MB | "
                     f"{measured / 1e6:.0f} MB | {ratio:.2f} | {modelled / 1e6:.1f} MB | "
                     f"{grown / 1e6:.1f} MB |")
    with open(args.table + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(args.table + ".tmp", args.table)
testing.finish()
