#!/usr/bin/python3
"""Convergence tables and plots of the diffusion field, rerunnable by
anyone: writes DOC/accuracy.md and DOC/figures/field_space_convergence.png,
DOC/figures/field_time_convergence.png.

usage: field_accuracy.py [--doc DIR] [--cello EXE]   (DIR defaults to doc/)

Space: the steady state (one implicit Euler step of 10^12 s, BoomerAMG) of
the clump (radius 30 µm, taper 32 µm on the
square, 36 µm on the disc; D = 1000, λ = 0.1) against the exact steady
field on the annulus 50 < r < 400 µm (images in the square's walls;
A K0 + B I0 in the disc), Q1 and Q2 under refinement. Time: a Gaussian
(σ0 = 50 µm) spreading for 4 s with decay, against the exact heat kernel,
Q2 on 128² cells, each scheme with dt halved three times; implicit Euler
also with lumped mass. Each row gives the error, the DoFs, the observed
order and the wall time of the time loop (summary.json; set-up excluded).
"""
import argparse
import json
import time as time_module
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure, write_text  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PRM = os.path.join(HERE, "..", "prms", "field-point-source.prm")


def run(cello, out, settings):
    command = [cello, PRM, "--quiet", "--output", out, "--set", "Output/VTK=false",
               "--set", "Scene/Output interval=0"]
    for s in settings:
        command += ["--set", s]
    subprocess.run(command, check=True)
    summary = json.load(open(os.path.join(out, "summary.json")))
    return summary["observables"], summary["wall time"]


def orders(errors, ratio=2.0):
    return [None] + [math.log(a / b) / math.log(ratio) for a, b in zip(errors, errors[1:])]


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def convergence_figure(curves, knob, error_name, path):
    """Two panels: the error against the knob (DoFs or dt), and against the
    wall time of the time loop; curves = {label: [(knob, time, error)]}."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for label, rows in curves.items():
        ax.loglog([r[0] for r in rows], [r[2] for r in rows], "o-", label=label)
        bx.loglog([r[1] for r in rows], [r[2] for r in rows], "o-", label=label)
    ax.set_xlabel(knob)
    bx.set_xlabel("wall time of the time loop [s] (set-up excluded)")
    for a in (ax, bx):
        a.set_ylabel(error_name)
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--doc", default=os.path.join(HERE, "..", "doc"))
    parser.add_argument("--cello", default=os.environ.get("CELLO") or
                        os.path.join(HERE, "..", "build", "cello"))
    args = parser.parse_args()
    work = os.path.join(HERE, "..", "output", "field-accuracy")
    figures = os.path.join(args.doc, "figures")
    os.makedirs(figures, exist_ok=True)

    space = {}
    cases = [("square", 1, [6, 7, 8, 9], 32), ("square", 2, [6, 7, 8], 32),
             ("disc", 1, [4, 5, 6, 7], 36), ("disc", 2, [4, 5, 6], 36)]
    for domain, degree, levels, taper in cases:
        rows = []
        for level in levels:
            o, wall = run(args.cello, os.path.join(work, f"{domain}-Q{degree}-{level}"),
                          [f"Field/Diffusion/Domain={domain}",
                           f"Field/Diffusion/Degree={degree}",
                           f"Field/Diffusion/Refinement={level}",
                           "Field/Source radius=30",
                           f"Field/Diffusion/Source smoothing={taper}",
                           # One implicit Euler step of 10^12 s is the steady
                           # state (to a relative 1/(λ dt) = 1e-11).
                           "Field/Diffusion/Time scheme=implicit Euler",
                           "Field/Diffusion/Preconditioner=BoomerAMG",
                           "Scene/End time=1e12", "Scene/Time step=1e12"])
            rows.append((level, o["field_dofs"], o["field_l2_error_vs_steady"], wall))
            print(f"{domain} Q{degree} level {level}: {rows[-1]}")
        space[(domain, degree)] = rows

    time = {}
    schemes = [("implicit Euler", False), ("implicit Euler", True),
               ("Crank-Nicolson", False), ("BDF2", False)]
    for scheme, lumped in schemes:
        rows = []
        for steps in [10, 20, 40, 80]:
            name = f"{scheme.replace(' ', '_')}{'-lumped' if lumped else ''}-{steps}"
            o, wall = run(args.cello, os.path.join(work, name),
                          [f"Field/Diffusion/Time scheme={scheme}",
                           f"Field/Diffusion/Lumped mass={'true' if lumped else 'false'}",
                           "Field/Diffusion/Initial condition=gaussian",
                           "Field/Source rate=0", "Field/Diffusion/Degree=2",
                           "Field/Diffusion/Refinement=7", "Scene/End time=4",
                           f"Scene/Time step={4 / steps!r}"])
            rows.append((4 / steps, o["field_l2_error_vs_gaussian"], wall))
            print(f"{scheme} lumped={lumped} dt {4 / steps}: {rows[-1]}")
        time[(scheme, lumped)] = rows

    # The benchmark of the accuracy issue: the zero-flux square of half
    # width 500 µm, D = 1000, λ = 0.1 (per minute there; the numbers are
    # what matters), a small source (radius 20 µm, smoothed over two cells)
    # at the centre, c = 0 at t = 0, to t = 100 (steady to e^−10); error
    # on 50 < r < 400 against the exact steady state of the box.
    bench = {}
    for degree, levels in [(1, [6, 7, 8]), (2, [6, 7])]:
        for level in levels:
            for dt in [1, 2, 5]:
                start = time_module.time ()
                o, wall = run(args.cello, os.path.join(work, f"bench-Q{degree}-{level}-{dt}"),
                              [f"Field/Diffusion/Degree={degree}",
                               f"Field/Diffusion/Refinement={level}",
                               "Field/Source radius=20",
                               "Field/Diffusion/Solver tolerance=1e-8",
                               "Scene/End time=100", f"Scene/Time step={dt}"])
                total = time_module.time () - start
                bench.setdefault((degree, level), []).append(
                    (dt, o["field_l2_error_vs_steady"], wall, total, o["field_dofs"]))
                print(f"benchmark Q{degree} level {level} dt {dt}: {bench[(degree, level)][-1]}")

    # Figures: error against DoFs, and error against dt, each with wall time.
    convergence_figure(
        {f"{domain}, Q{degree}": [(r[1], r[3], r[2]) for r in rows]
         for (domain, degree), rows in space.items()},
        "DoFs", "relative L2 error vs exact steady state",
        os.path.join(figures, "field_space_convergence.png"))
    convergence_figure(
        {scheme + (", lumped" if lumped else ""): [(r[0], r[2], r[1]) for r in rows]
         for (scheme, lumped), rows in time.items()},
        "dt [s]", "relative L2 error vs exact heat kernel",
        os.path.join(figures, "field_time_convergence.png"))

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for (degree, level), rows in bench.items():
        ax.loglog([r[2] for r in rows], [r[1] for r in rows], "o-",
                  label=f"Q{degree}, {2 ** level}² cells, dt = 1, 2, 5")
    ax.axhline(1e-3, color="0.5", lw=0.8)
    ax.axvline(0.36, color="tab:green", ls="--", lw=1, label="cello's target, 0.36 s")
    ax.axvline(3.6, color="tab:red", ls=":", lw=1,
               label="finite-volume solver, 1e-3 in 3.6 s")
    ax.set_xlabel("wall time of the time loop [s] (set-up excluded)")
    ax.set_ylabel("relative L2 error at t = 100 vs the exact steady state")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, os.path.join(figures, "field_benchmark_work_precision.png"))

    text = ["# Accuracy of the diffusion field", "",
            "Generated by `/usr/bin/python3 postprocess/field_accuracy.py` "
            "(about three minutes; runs into `output/field-accuracy/`). "
            "The ctest suite asserts the orders on fewer levels "
            "(`scene.field_convergence`, `scene.field_convergence_disc`, "
            "`scene.field_time_order`).", "",
            "## In space", "", "![space](figures/field_space_convergence.png)", ""]
    for (domain, degree), rows in space.items():
        p = orders([r[2] for r in rows])
        text += [f"**{domain}, Q{degree}**", "",
                 table(["refinement", "DoFs", "L2 error", "order", "loop time [s]"],
                       [(str(r[0]), f"{r[1]:.0f}", f"{r[2]:.3e}",
                         "—" if q is None else f"{q:.2f}", f"{r[3]:.2f}")
                        for r, q in zip(rows, p)]), ""]
    text += ["## In time", "", "![time](figures/field_time_convergence.png)", ""]
    for (scheme, lumped), rows in time.items():
        p = orders([r[1] for r in rows])
        text += [f"**{scheme}{', lumped mass' if lumped else ''}**", "",
                 table(["dt [s]", "L2 error", "order", "loop time [s]"],
                       [(f"{r[0]:g}", f"{r[1]:.3e}", "—" if q is None else f"{q:.2f}",
                         f"{r[2]:.2f}") for r, q in zip(rows, p)]), ""]
    text += ["## Work–precision: the zero-flux box benchmark", "",
             "The square [−500, 500]² with zero flux, D = 1000, λ = 0.1, a "
             "source of radius 20 smoothed over two cells at the centre, "
             "c = 0 at t = 0, run to t = 100 (steady to e^−10); relative L2 "
             "error on 50 < r < 400 against the exact steady state of the box "
             "(the source's K0 and its wall images); Crank–Nicolson, "
             "Jacobi-CG to 1e-8, one process. A leading finite-volume solver "
             "reaches 1e-3 in 3.6 s on this machine; cello's target is 1e-3 "
             "in ≤ 0.36 s. 'Loop' is the time loop (summary.json), 'total' "
             "the whole process (start-up, MPI, mesh, assembly).", "",
             "![benchmark](figures/field_benchmark_work_precision.png)", ""]
    best = None
    rows_out = []
    for (degree, level), rows in bench.items():
        for dt, error, wall, total, dofs in rows:
            rows_out.append((f"Q{degree}", f"{2 ** level}²", f"{dofs:.0f}", f"{dt:g}",
                             f"{error:.2e}", f"{wall:.3f}", f"{total:.2f}"))
            if error <= 1e-3 and (best is None or wall < best[2]):
                best = (f"Q{degree}, {2 ** level}² cells, dt = {dt:g}", error, wall, total)
    text += [table(["element", "cells", "DoFs", "dt", "L2 error", "loop [s]", "total [s]"],
                   rows_out), ""]
    if best:
        text += [f"Cheapest run at or below 1e-3: **{best[0]}**, error {best[1]:.2e} in "
                 f"**{best[2]:.2f} s** of time loop ({best[3]:.2f} s for the whole process).", ""]
    consistent = time[("implicit Euler", False)][-1][1]
    lumped = time[("implicit Euler", True)][-1][1]
    text += ["Lumping the mass matrix keeps c ≥ 0 with implicit Euler "
             "(`scene.field_positivity_and_balance`). Here, with Q2 on 128² "
             "cells, the time error dominates: at the smallest dt lumping "
             f"changes the implicit Euler error by {100 * (lumped / consistent - 1):+.2f} %. "
             "The work–precision studies of the coupled scenes and the cell "
             "mechanics are still to come.", ""]
    write_text(os.path.join(args.doc, "accuracy.md"), "\n".join(text))
    print(f"wrote {os.path.join(args.doc, 'accuracy.md')}")


if __name__ == "__main__":
    main()
