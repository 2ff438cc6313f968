#!/usr/bin/python3
# labels: stability
# ctest: stability.time_step_limit --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output time_step_limit
# ctest: stability.stiff --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output stiff
# ctest: stability.volume --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output volume
# ctest: stability.energy --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output energy
# ctest: stability.contact --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output contact
# ctest: stability.field --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output field
# ctest: stability.nan_injection --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output nan_injection
# ctest: stability.long_aggregation --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/stability-output long_aggregation
"""The stability suite (ctest label 'stability'): hard cases with their
thresholds, each also run in a deliberately broken variant (its guard or
its remedy turned off) that the same check must reject, so that no case
passes by construction. doc/stability.md lists the cases.

usage: stability_cases.py --cello EXE --prms DIR --output DIR CASE
"""
import math
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prms", "output")
parser.add_argument("case")
args = parser.parse_args()
HERE = os.path.dirname(os.path.abspath(__file__))
failures = []


def run(name, prm, settings, expect_status=0):
    """Runs cello; returns (status, stderr, summary or None, statistics rows)."""
    out = os.path.join(args.output, args.case, name)
    shutil.rmtree(out, ignore_errors=True)
    command = [args.cello, prm, "--quiet", "--output", out, *testing.sets(settings)]
    result = subprocess.run(command, capture_output=True, text=True)
    summary, rows = None, []
    if os.path.exists(os.path.join(out, "summary.json")):
        summary = testing.read_summary(out)
    if os.path.exists(os.path.join(out, "statistics.csv")):
        rows = testing.read_statistics(out)
    if expect_status is not None and result.returncode != expect_status:
        sys.exit(f"{name}: exit status {result.returncode}, expected {expect_status}\n"
                 f"command: {' '.join(command)}\n{result.stderr}")
    return result.returncode, result.stderr, summary, rows, out


def expect(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def column(rows, name):
    return [float(r[name]) for r in rows]


def limit_of(prm, settings):
    """The stability limit cello states when it refuses dt = 1 s."""
    # Output interval 0: the shipped intervals are shorter than 1 s, which
    # is refused before the stability limit is known.
    status, stderr, _, _, _ = run("limit", prm, settings + ["Scene/Time step=1", "Scene/End time=10",
                                                       "Scene/Output interval=0"], 1)
    match = re.search(r"set Scene/Time step <= ([0-9.eE+-]+)", stderr)
    if not match:
        sys.exit(f"no allowed time step in the refusal:\n{stderr}")
    return float(match.group(1))


COMPRESSION = os.path.join(args.prms, "compression-cell1.prm")
QUIET = ["Output/VTK=false"]


def bounded(rows, summary, z_rest):
    """A compression run stayed bounded: completed, the top node between
    the substrate and twice its rest height, the volume exact, and the
    kinetic energy at the end below its largest value."""
    if summary is None or summary["status"] != "completed":
        return False
    top = column(rows, "top_node_z")
    kinetic = column(rows, "kinetic_energy")
    volume = column(rows, "max_relative_volume_error")
    return (all(math.isfinite(z) and 0 <= z <= 2 * z_rest for z in top)
            and max(volume) <= 1e-10 and kinetic[-1] <= max(kinetic))


def case_time_step_limit():
    """dt at 0.5 and 0.9 of the estimated limit bounded over 1e5 steps; at
    1.1 refused under 'refuse' (naming the allowed dt) and bounded under
    'substep'. Broken variant: 2.5 times the limit, unchecked, must not
    pass the same check."""
    limit = limit_of(COMPRESSION, QUIET)
    print(f"stability limit of compression-cell1: {limit:.4g} s")
    _, _, s0, r0, _ = run("rest", COMPRESSION, QUIET + ["Scene/End time=0"])
    z_rest = float(r0[0]["top_node_z"])
    for fraction in (0.5, 0.9):
        dt = fraction * limit
        _, _, summary, rows, _ = run(f"dt-{fraction}", COMPRESSION, QUIET + [
            f"Scene/Time step={dt!r}", f"Scene/End time={1e5 * dt!r}",
            f"Scene/Output interval={1000 * dt!r}"])
        expect(summary["steps"] >= 100000 and bounded(rows, summary, z_rest),
               f"dt = {fraction} × limit: {summary['steps']} steps, bounded")
    dt = 1.1 * limit
    status, stderr, _, _, _ = run("refused", COMPRESSION, QUIET + [f"Scene/Time step={dt!r}",
                                                                 f"Scene/Output interval={1000 * dt!r}"], 1)
    expect(f"{limit:.3g}" in stderr, f"dt = 1.1 × limit refused, naming {limit:.3g}")
    _, _, summary, rows, _ = run("substep", COMPRESSION, QUIET + [
        f"Scene/Time step={dt!r}", "Scene/Time step control=substep",
        f"Scene/End time={2e4 * dt!r}", f"Scene/Output interval={500 * dt!r}"])
    expect(bounded(rows, summary, z_rest) and
           summary["observables"]["substeps_per_step"] == 2,
           "dt = 1.1 × limit with substep: bounded, 2 sub-steps per step")
    status, _, summary, rows, _ = run("broken-unchecked", COMPRESSION, QUIET + [
        f"Scene/Time step={2.5 * limit!r}", "Scene/Time step control=unchecked",
        f"Scene/End time={2e4 * 2.5 * limit!r}",
        f"Scene/Output interval={500 * 2.5 * limit!r}"], None)
    # Caught by the check, not refused for another reason before it ran.
    expect(status != 1 and not bounded(rows, summary, z_rest),
           f"broken variant (2.5 × limit, unchecked) is caught (exit {status})")


def case_stiff():
    """k_elas × 1000, links × 1000 and a tenfold load at the shipped dt:
    refused under 'refuse', bounded under 'substep' and 'adaptive'; the
    same unchecked must fail the check."""
    _, _, _, r0, _ = run("rest", COMPRESSION, QUIET + ["Scene/End time=0"])
    z_rest = float(r0[0]["top_node_z"])
    cases = {"stiff-shape-memory": ["Shape memory/Stiffness=10000"],
             "stiff-links": ["Cytoskeleton/Stiffness=10000"],
             "tenfold-load": ["Load/Force=0, 0, -50", "Shape memory/Stiffness=1000"]}
    for name, extra in cases.items():
        run(f"{name}-refuse", COMPRESSION, QUIET + extra, 1)
        for control in ("substep", "adaptive"):
            _, _, summary, rows, _ = run(f"{name}-{control}", COMPRESSION, QUIET + extra + [
                f"Scene/Time step control={control}", "Scene/Maximum node displacement=0.05"])
            expect(bounded(rows, summary, z_rest),
                   f"{name} with {control}: bounded "
                   f"({summary['observables']['substeps_per_step']:.0f} sub-steps per step)")
        status, _, summary, rows, _ = run(f"{name}-broken", COMPRESSION, QUIET + extra + [
            "Scene/Time step control=unchecked"], None)
        expect(not bounded(rows, summary, z_rest),
               f"{name} unchecked (broken variant) is caught (exit {status})")


def case_volume():
    """Volume exact to 1e-10 (relative) at every output over 1e5 steps of
    compression; a projection that cannot converge stops the run naming
    the cell; the check rejects a run without the volume constraint."""
    base = QUIET + ["Scene/End time=10", "Scene/Output interval=0.01"]
    _, _, summary, rows, _ = run("compression", COMPRESSION, base)
    worst = max(column(rows, "max_relative_volume_error"))
    expect(summary["steps"] >= 100000 and worst <= 1e-10,
           f"compression, {summary['steps']} steps: volume error at most {worst:.1e}")
    status, stderr, _, _, _ = run("not-converging", COMPRESSION, QUIET + [
        "Constraints/Maximum iterations=1", "Constraints/Tolerance=1e-15",
        "Load/Force=0, 0, -20"], 2)
    expect("did not converge" in stderr and re.search(r"at cell \d+", stderr) is not None,
           "a non-convergent projection names the cell: " + stderr.strip().splitlines()[-1][:160])
    _, _, summary, rows, _ = run("broken-no-volume", COMPRESSION, base + [
        "Scene/Effects=shape memory, substrate, fixed nodes, load, cytoskeleton"])
    volume = column(rows, "total_volume")
    drift = max(abs(v / volume[0] - 1) for v in volume)
    expect(drift > 1e-10, f"broken variant (no volume constraint) drifts by {drift:.1e}")


def case_energy():
    """With drag and no driving, the elastic energy of the 'energy' form
    never increases under the overdamped integrator (relative 1e-12,
    every step). The 'paper' form, which is no gradient, must not pass."""
    base = QUIET + ["Scene/Effects=shape memory, load", "Scene/Integrator=overdamped",
                    "Scene/Time step=2e-4", "Scene/End time=0.3",
                    "Scene/Output interval=2e-4", "Load/Release time=0.05"]

    def increases(rows):
        e = [float(r["elastic_energy"]) for r in rows if float(r["time"]) > 0.05 + 1e-9]
        return max((b - a) / a for a, b in zip(e, e[1:]) if a > 0), len(e)

    _, _, _, rows, _ = run("energy-form", COMPRESSION, base + ["Shape memory/Form=energy"])
    worst, n = increases(rows)
    expect(worst <= 1e-12, f"energy form, {n} steps after release: largest relative "
                           f"increase {worst:.1e} (<= 1e-12)")
    _, _, _, rows, _ = run("broken-paper-form", COMPRESSION, base + ["Shape memory/Form=paper"])
    worst, n = increases(rows)
    expect(worst > 1e-12, f"broken variant (paper form, not a gradient): increase {worst:.1e}")


def case_contact():
    """A head-on collision at about the largest speed the contact allows
    does not pass through; 100 cells pulled together on a small substrate
    never interpenetrate beyond Contact/Distance. Without contact both
    must fail the check."""
    head_on = os.path.join(HERE, "head_on.prm")
    _, _, summary, rows, _ = run("head-on", head_on, QUIET)
    depth = max(column(rows, "contact_max_penetration"))
    step = max(column(rows, "contact_largest_node_step"))
    gap = abs(float(rows[-1]["mean_distance_to_clump"]))
    # Pressed together by about 60 pN each, the cells flatten against each
    # other (volume kept); passing through would bring both centroids to
    # the centre, as the broken variant shows.
    expect(depth <= 0.5 and 2 * gap > 0.5,
           f"head-on: penetration at most {depth:.3f} µm, largest node step {step:.3f} µm, "
           f"cells end {gap:.2f} µm from the centre")
    # adaptive: sub-steps short enough that no node moves more than 0.1 µm
    # in one, judged by the speed of the last sub-step (so from the second
    # step on: the cells start at rest). At 0.46 µm per step that takes 5.
    _, _, summary, rows, _ = run("head-on-adaptive", head_on, QUIET + [
        "Scene/Time step control=adaptive", "Scene/Maximum node displacement=0.1"])
    largest = summary["observables"]["substeps_largest"]
    expect(largest >= 4 and max(column(rows, "contact_max_penetration")) <= 0.5,
           f"head-on, adaptive to 0.1 µm per sub-step: up to {largest:.0f} sub-steps, "
           f"penetration at most {max(column(rows, 'contact_max_penetration')):.3f} µm")
    _, _, summary, rows, _ = run("broken-head-on", head_on, QUIET + [
        "Scene/Effects=shape memory, chemotaxis, incompressibility"])
    gap = abs(float(rows[-1]["mean_distance_to_clump"]))
    expect(gap < 1, f"broken variant (no contact): the cells pass into each other ({gap:.2f} µm)")
    crowd = QUIET + ["Cells/Number of cells=100", "Cells/Spacing=10.5", "Scene/End time=40",
                     "Scene/Output interval=0.5", "Chemotaxis/Stiffness=0.05",
                     # Penetration is about the pressure over the contact
                     # stiffness: a crowd needs stiffer contact, and that
                     # needs sub-steps (the limit falls to 2 ms).
                     "Contact/Stiffness=100", "Scene/Time step control=substep"]
    _, _, summary, rows, _ = run("crowd", head_on, crowd)
    depth = max(column(rows, "contact_max_penetration"))
    volume = max(column(rows, "max_relative_volume_error"))
    expect(summary["status"] == "completed" and depth <= 0.5 and volume <= 1e-10,
           f"100 cells crowded: penetration at most {depth:.3f} µm, volume error {volume:.1e}")
    _, _, summary, rows, _ = run("broken-crowd", head_on, crowd + ["Contact/Stiffness=0.25"])
    depth = max(column(rows, "contact_max_penetration"))
    expect(depth > 0.5, f"broken variant (contact 400 times softer): penetration {depth:.2f} µm")


def case_field():
    """Crank–Nicolson on discontinuous data (a box) with the Rannacher
    start shows no oscillation (c >= −1e-6 max c at every output), and
    without it does; a mesh refined at the clump stays bounded by the
    steady maximum and non-negative over a long run."""
    prm = os.path.join(args.prms, "field-point-source.prm")
    # Decay slowed (λ = 1e-4 /s) so that c does not vanish over the run
    # and the ratio min/max measures the oscillation, not the decay.
    box = QUIET + ["Field/Diffusion/Initial condition=box", "Field/Diffusion/Initial width=100",
                   "Field/Source rate=0", "Field/Decay rate=1e-4",
                   "Field/Diffusion/Time scheme=Crank-Nicolson",
                   "Scene/Time step=20", "Scene/End time=200", "Scene/Output interval=20"]

    def undershoot(rows):
        return max(-float(r["field_min"]) / float(r["field_max"]) for r in rows[1:])

    _, _, _, rows, _ = run("box-rannacher", prm, box)
    u = undershoot(rows)
    expect(u <= 1e-6, f"CN + Rannacher on a box: largest undershoot {u:.1e} of max c")
    _, _, _, rows, _ = run("broken-box-plain-cn", prm, box + ["Field/Diffusion/Rannacher start=false"])
    u = undershoot(rows)
    expect(u > 1e-6, f"broken variant (plain CN): undershoot {u:.1e} of max c")
    refined = QUIET + ["Field/Diffusion/Source refinement=3", "Scene/End time=2000",
                       "Scene/Time step=5", "Scene/Output interval=50"]
    def refined_stable(rows):
        top = column(rows, "field_max")
        low = min(column(rows, "field_min"))
        over = max(top) / top[-1] - 1
        settled = abs(top[-1] - top[-2]) / top[-1]
        return (low >= -1e-9 * max(top) and over <= 1e-3 and settled <= 1e-6), \
            f"min c {low:.1e}, max c at most {over:.1e} above its final value, " \
            f"last change {settled:.1e}"

    _, _, _, rows, _ = run("refined-clump", prm, refined)
    ok, text = refined_stable(rows)
    expect(ok, "refined clump, 400 CN steps: " + text)
    _, _, _, rows, _ = run("broken-refined-clump", prm, refined + [
        "Field/Diffusion/Rannacher start=false"])
    ok, text = refined_stable(rows)
    expect(not ok, "broken variant (plain CN) on the refined clump: " + text)


def case_nan_injection():
    """A NaN put into one node's force stops the run in that step, naming
    step, cell and node, with the last good output and the failure dump;
    with the guards off the same run does not stop there."""
    prm = os.path.join(args.prms, "compression-cell1.prm")
    inject = ["Scene/Effects=shape memory, incompressibility, substrate, fixed nodes, load, "
              "cytoskeleton, fault injection", "Fault injection/Step=1234",
              "Fault injection/Cell=0", "Fault injection/Node=7", "Scene/Output interval=0.01"]
    status, stderr, summary, rows, out = run("nan", prm, inject, 2)
    expect("step 1234 " in stderr and "node 7 of cell 0 has a non-finite force" in stderr,
           "NaN injection stops in step 1234 naming node 7 of cell 0: " +
           stderr.strip().splitlines()[-1][:140])
    expect(summary["status"] == "failed" and summary["steps"] == 1234,
           "summary.json: failed at step 1234")
    last = float(rows[-1]["time"])
    expect(all(math.isfinite(float(v)) for r in rows for k, v in r.items() if v) and
           last <= 0.1234, f"statistics.csv holds only good rows (last t = {last})")
    dump = os.path.join(out, "failure")
    state = open(os.path.join(dump, "state_last_good.csv")).read().splitlines()
    expect(state[0].startswith("# step 1233") and len(state) == 2 + 66 and
           all("nan" not in line for line in state) and
           os.path.exists(os.path.join(dump, "cells_last_good.vtp")),
           "failure/ holds the last good state (step 1233, 66 nodes, finite)")
    status, stderr, summary, rows, out = run("broken-no-guards", prm,
                                             inject + ["Scene/Step guards=false"], None)
    expect("has a non-finite force" not in stderr,
           f"broken variant (guards off): nothing names the bad force (exit {status}: "
           f"{(stderr.strip().splitlines() or [''])[-1][:100]})")
    # Even so the run does not end "completed": its first row that is not
    # a number stops it (exit 2, status failed, naming the column).
    expect(status == 2 and summary["status"] == "failed" and
           "not a finite number" in summary.get("error", "") and
           "Step guards are off" in summary.get("error", ""),
           f"guards off: the non-finite statistics stop the run (exit {status}, "
           f"status {summary['status']}: {summary.get('error', '')[:120]})")


def case_long_aggregation():
    """The fixed-field aggregation, 36 cells × 75,000 steps (2.7e6 cell
    steps): no NaN, total volume constant to 1e-10, no cell lost."""
    prm = os.path.join(args.prms, "aggregation-fixed.prm")
    _, _, summary, rows, _ = run("aggregation", prm, QUIET)
    volume = column(rows, "total_volume")
    drift = max(abs(v / volume[0] - 1) for v in volume)
    expect(summary["status"] == "completed" and summary["cells"] == 43 and
           summary["steps"] * 36 >= 1e6 and drift <= 1e-10,
           f"aggregation: {summary['steps']} steps × {summary['cells']} cells, "
           f"total volume drift {drift:.1e}")


CASES = {"time_step_limit": case_time_step_limit, "stiff": case_stiff,
         "volume": case_volume, "energy": case_energy, "contact": case_contact,
         "field": case_field, "nan_injection": case_nan_injection,
         "long_aggregation": case_long_aggregation}
if args.case not in CASES:
    sys.exit(f"unknown case {args.case}; cases: {', '.join(CASES)}")
CASES[args.case]()
if failures:
    sys.exit(f"{len(failures)} check(s) failed")
