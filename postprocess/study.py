#!/usr/bin/python3
"""Work–precision studies: what each knob's accuracy costs in time.

usage: study.py STUDY.prm [STUDY.prm ...] [--quick] [--check]
                [--cello EXE] [--output DIR] [--doc DIR]

A study (prms/studies/*.prm) names a base scene, fixed settings, curves
(one per scheme or resolution, each a set of --set overrides), a knob swept
along every curve, the error measure and, unless the scene reports its own
error against an analytic solution, the settings of a fine reference run
(applied on top of each curve's; identical reference runs are made once).
For every run the script records the error, the wall time of the time loop
and its per-phase timings (summary.json); it writes DIR/NAME/study.csv,
DIR/NAME/study.json (observed orders, the cheapest run within the study's
tolerance) and DIR/NAME/work_precision.png (error against the knob's step
size and against wall time, log–log, one curve each).

--quick uses the study's Quick subsection (fewer, cheaper runs: the ctest
label 'study'); --check then asserts, per curve, that the error falls as
the deterministic work rises (summary.json "work": node-steps, field
DoF-steps, solver iterations; never wall time) and that the fitted order
lies within Order tolerance of Expected orders. --doc DIR writes DIR/figures/study_NAME.png and
DIR/accuracy.md from all the studies given (accuracy_report.py), each
section's text from the study's Description.

Curves whose accuracy knob is another entry (a quasi-static solver's
tolerance against the relaxation time of a time-stepping run) name it in
Curve knobs: 'label: ENTRY = v1, v2, ... (RULE)', RULE a Knob size rule;
the figure's left panel is then the error against the deterministic work.

Error measures (Error):
  observable NAME   the scene's own observable (an analytic error), final
  final NAME        |x − x_ref| of a final observable
  series COLUMN     max over output times of |x(t) − x_ref(t)| (statistics.csv)
  field samples     relative L2 distance of the final fields, from
                    field_samples.csv (Output/Field samples)
  node positions    RMS distance of the final node positions [µm], from
                    the last cells .vtp
  node positions median
                    the median over cells of each cell's largest node
                    distance [µm]
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from output_files import save_figure, write_json, write_text  # noqa: E402
from vtk_surface import read_pvd, read_vtp  # noqa: E402

ENTRIES = {
    "Title": "", "Description": "", "Base scene": None, "Settings": "",
    "Curves": "", "Knob": None, "Knob template": "{}", "Knob values": None,
    "Knob size": "value", "Knob label": "", "Error": None,
    "Error label": "", "Reference settings": "", "Expected orders": "",
    "Order tolerance": "0.25", "Tolerance": "", "Shipped scene": "",
    "Shipped setting": "", "Cost": "wall time", "Curves are": "methods",
    "Curve knobs": "",
}
QUICK_ENTRIES = {"Knob values", "Reference settings", "Settings", "Curves",
                 "Curve knobs"}


class StudyError(Exception):
    pass


def read_study(path):
    """The entries of subsection Study (and of its subsection Quick)."""
    values, quick, stack = {}, {}, []
    with open(path) as f:
        for number, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            where = f"{path}:{number}"
            if not line:
                continue
            words = line.split(None, 1)
            if words[0] == "subsection":
                name = words[1].strip() if len(words) > 1 else ""
                allowed = ["Study"] if not stack else ["Quick"] if stack == ["Study"] else []
                if name not in allowed:
                    raise StudyError(f"{where}: subsection '{name}' not allowed here "
                                     f"(allowed: {', '.join(allowed) or 'none'})")
                stack.append(name)
            elif words[0] == "end":
                if not stack:
                    raise StudyError(f"{where}: 'end' without a subsection")
                stack.pop()
            elif words[0] == "set" and len(words) > 1 and "=" in words[1]:
                key, value = (s.strip() for s in words[1].split("=", 1))
                if not stack:
                    raise StudyError(f"{where}: 'set' outside subsection Study")
                target, allowed = (quick, QUICK_ENTRIES) if stack[-1] == "Quick" \
                    else (values, set(ENTRIES))
                if key not in allowed:
                    raise StudyError(f"{where}: unknown entry '{key}'; allowed: "
                                     f"{', '.join(sorted(allowed))}")
                target[key] = value
            else:
                raise StudyError(f"{where}: expected 'subsection', 'set A = B' or 'end'")
    if stack:
        raise StudyError(f"{path}: subsection '{stack[-1]}' is not closed")
    for key, default in ENTRIES.items():
        if default is None and key not in values:
            raise StudyError(f"{path}: Study/{key} is required")
        values.setdefault(key, default)
    values["name"] = os.path.splitext(os.path.basename(path))[0]
    values["directory"] = os.path.dirname(os.path.abspath(path))
    return values, quick


def settings_list(text):
    return [s.strip() for s in text.split(";") if s.strip()]


def parse_curves(text):
    """[(label, [settings], [reference settings])]: 'label: A=1; B=2 |
    label2: ...'; a setting written 'reference A=1' applies to that
    curve's reference run only (after Reference settings)."""
    if not text.strip():
        return [("", [], [])]
    curves = []
    for part in text.split("|"):
        label, _, rest = part.partition(":")
        settings = settings_list(rest)
        own = [x for x in settings if not x.startswith("reference ")]
        reference = [x[len("reference "):].strip() for x in settings
                     if x.startswith("reference ")]
        curves.append((label.strip(), own, reference))
    return curves


def parse_orders(text, where):
    orders = {}
    for part in text.split("|"):
        if part.strip():
            label, _, value = part.rpartition(":")
            value = value.strip()
            at_least = value.startswith(">=")
            try:
                orders[label.strip()] = (float(value[2:] if at_least else value), at_least)
            except ValueError:
                raise StudyError(f"{where}: Expected orders: '{part}' is not "
                                 "'label: order' or 'label: >= order'")
    return orders


def parse_curve_knobs(text, where):
    """{label: (entry, [values], size rule)} from Curve knobs: 'label: ENTRY
    = v1, v2, v3 (RULE) | ...', for curves whose knob is another entry than
    Study/Knob (a solver tolerance against a relaxation time, say); RULE is
    a Knob size rule, 'value' if omitted."""
    knobs = {}
    for part in text.split("|"):
        if not part.strip():
            continue
        label, _, rest = part.partition(":")
        entry, equals, values = rest.partition("=")
        rule = "value"
        values = values.strip()
        if values.endswith(")") and "(" in values:
            values, _, rule = values[:-1].rpartition("(")
            rule = rule.strip()
        values = [v.strip() for v in values.split(",") if v.strip()]
        if not equals or not entry.strip() or not values or \
                rule not in ("value", "2^-value", "1/value"):
            raise StudyError(f"{where}: Curve knobs: '{part.strip()}' is not "
                             "'label: ENTRY = v1, v2, ... (value|1/value|2^-value)'")
        knobs[label.strip()] = (entry.strip(), values, rule)
    return knobs


def curve_knob(study, label, values, knobs):
    """(entry, [(value, setting)], size rule) of the curve @p label."""
    if label in knobs:
        entry, own, rule = knobs[label]
        return entry, [(v, f"{entry}={v}") for v in own], rule
    return study["Knob"], [(v, f"{study['Knob']}={study['Knob template'].format(v)}")
                           for v in values], study["Knob size"]


def step_size(rule, value):
    v = float(value)
    return {"value": v, "2^-value": 2.0 ** -v, "1/value": 1.0 / v}[rule]


class Runner:
    def __init__(self, cello, work, reuse=False):
        self.cello, self.work, self.done = cello, work, {}
        # --reuse: runs of an earlier call with the same final settings
        # (settings.json beside their summary.json) are taken as they are.
        self.earlier = {}
        if reuse and os.path.isdir(work):
            for name in sorted(os.listdir(work)):
                path = os.path.join(work, name, "settings.json")
                if os.path.exists(path) and os.path.exists(
                        os.path.join(work, name, "summary.json")):
                    saved = json.load(open(path))
                    self.earlier[(saved["scene"], tuple(map(tuple, saved["final"])))] = \
                        os.path.join(work, name)

    def run(self, scene, settings):
        """Runs cello once per distinct settings list; returns the result."""
        # Runs with the same final value of every entry are the same run.
        final = {}
        for s in settings:
            entry, _, value = s.partition("=")
            final.pop(entry.strip(), None)
            final[entry.strip()] = value.strip()
        key = (scene, tuple(sorted(final.items())))
        if key in self.done:
            return self.done[key]
        if key in self.earlier:
            out = self.earlier[key]
            summary = json.load(open(os.path.join(out, "summary.json")))
            self.done[key] = {"output": out, "summary": summary}
            return self.done[key]
        out = os.path.join(self.work, f"run_{len(self.done) + len(self.earlier):03d}")
        command = [self.cello, scene, "--quiet", "--output", out]
        for s in settings:
            command += ["--set", s]
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0 and "explicit stability limit" in result.stderr:
            # A time step the integrator cannot take is a result, not a
            # failure of the study: that curve stops short there.
            self.done[key] = None
            return None
        if result.returncode != 0:
            raise StudyError("run failed: " + " ".join(f"'{c}'" for c in command) +
                             "\n" + result.stderr.strip())
        summary = json.load(open(os.path.join(out, "summary.json")))
        write_json(os.path.join(out, "settings.json"),
                   {"scene": scene, "final": [list(k) for k in key[1]]})
        self.done[key] = {"output": out, "summary": summary}
        return self.done[key]


def read_statistics(output):
    with open(os.path.join(output, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows


def read_samples(output):
    path = os.path.join(output, "field_samples.csv")
    if not os.path.exists(path):
        raise StudyError(f"{path} missing: the study needs Output/Field samples > 0")
    with open(path) as f:
        return [(float(r["weight"]), float(r["c"])) for r in csv.DictReader(f)]


def final_positions(output):
    series = read_pvd(os.path.join(output, "cells.pvd"))
    return read_vtp(series[-1][1])[0]


def measure(kind, run, reference):
    """The error of @p run against @p reference (or its own observable)."""
    words = kind.split(None, 1)
    what, name = words[0], (words[1] if len(words) > 1 else "")
    observables = run["summary"]["observables"]
    if what == "observable":
        if name not in observables:
            raise StudyError(f"observable '{name}' not in {run['output']}/summary.json")
        return observables[name]
    if reference is None:
        raise StudyError(f"Error = {kind} needs Reference settings")
    if what == "final":
        return abs(observables[name] - reference["summary"]["observables"][name])
    if what == "series":
        a, b = read_statistics(run["output"]), read_statistics(reference["output"])
        ref = {round(float(r["time"]), 9): float(r[name]) for r in b}
        common = [(float(r[name]), ref[round(float(r["time"]), 9)]) for r in a
                  if round(float(r["time"]), 9) in ref]
        if len(common) < 2:
            raise StudyError(f"{run['output']}: fewer than two output times shared "
                             "with the reference run")
        return max(abs(x - y) for x, y in common)
    if what == "field":
        a, b = read_samples(run["output"]), read_samples(reference["output"])
        if len(a) != len(b):
            raise StudyError("field samples differ in number between a run and its reference")
        difference = sum(w * (ca - cb) ** 2 for (w, ca), (_, cb) in zip(a, b))
        norm = sum(w * y ** 2 for w, y in b)
        return math.sqrt(difference / norm)
    if what == "node":
        a, b = final_positions(run["output"]), final_positions(reference["output"])
        if len(a) != len(b):
            raise StudyError("node counts differ between a run and its reference")
        distances = [math.dist(p, q) for p, q in zip(a, b)]
        if name == "positions median":
            # The median over cells of each cell's largest node distance:
            # robust to the few cells whose nodes cross an element edge of
            # a C0 field at a slightly different time.
            cells = series_cells(run["output"], len(distances))
            largest = sorted(max(distances[i] for i in nodes) for nodes in cells)
            return largest[len(largest) // 2]
        return math.sqrt(sum(d * d for d in distances) / len(distances))
    raise StudyError(f"unknown Error '{kind}': use observable NAME, final NAME, "
                     "series COLUMN, field samples, node positions or node "
                     "positions median")


def series_cells(output, n_nodes):
    """The node indices of each cell of the last .vtp (its cell_id data)."""
    series = read_pvd(os.path.join(output, "cells.pvd"))
    points, triangles, facet_data = read_vtp(series[-1][1])
    cell_of = [None] * n_nodes
    for triangle, cell in zip(triangles, facet_data["cell_id"]):
        for i in triangle:
            cell_of[i] = int(cell)
    cells = {}
    for i, c in enumerate(cell_of):
        cells.setdefault(c, []).append(i)
    return list(cells.values())


def fitted_order(points):
    """Least-squares slope of log error against log step size."""
    xs = [math.log(h) for h, e in points if e > 0]
    ys = [math.log(e) for h, e in points if e > 0]
    if len(xs) < 2:
        return None
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else None


def base_scene(study, path):
    """The absolute path of Study/Base scene (relative to the study file)."""
    scene = os.path.normpath(os.path.join(study["directory"], study["Base scene"]))
    if not os.path.exists(scene):
        raise StudyError(f"{path}: Base scene '{study['Base scene']}' not found ({scene})")
    return scene


def validate_study(path, args):
    """Checks a study without running it: its entries, and every scene it
    would run (base + settings + each curve with the first knob value, and
    its reference) through cello --check."""
    study, quick = read_study(path)
    cost_key(study)
    parse_orders(study["Expected orders"], study["name"])
    scene = base_scene(study, path)
    for variant in (study, dict(study, **quick)):
        base = settings_list(variant["Settings"])
        values = [v.strip() for v in variant["Knob values"].split("|")]
        knobs = parse_curve_knobs(variant["Curve knobs"], path)
        for label, curve, own_reference in parse_curves(variant["Curves"]):
            # The coarsest knob value: the checks are the same for all, and
            # a --check of the finest would build its whole mesh.
            runs = [[curve_knob(study, label, values, knobs)[1][0][1]]]
            if variant["Reference settings"] or own_reference:
                runs.append(settings_list(variant["Reference settings"]) + own_reference)
            for extra in runs:
                command = [args.cello, "--check", "--quiet", scene]
                for s in base + curve + extra:
                    command += ["--set", s]
                result = subprocess.run(command, capture_output=True, text=True)
                # A knob value above the stability limit is a result.
                if result.returncode != 0 and "explicit stability limit" not in result.stderr:
                    raise StudyError(f"{path}: curve '{label}' with {extra}: "
                                     + result.stderr.strip())
    print(f"{study['name']}: valid")


def run_study(path, args):
    study, quick = read_study(path)
    if args.quick:
        study.update(quick)
    name = study["name"]
    scene = base_scene(study, path)
    work = os.path.join(args.output, name + ("-quick" if args.quick else ""))
    if os.path.isdir(work) and not args.reuse:
        shutil.rmtree(work)
    os.makedirs(work, exist_ok=True)
    runner = Runner(args.cello, work, args.reuse)
    base = settings_list(study["Settings"])
    reference_settings = settings_list(study["Reference settings"])
    values = [v.strip() for v in study["Knob values"].split("|")]
    if study["Knob size"] not in ("value", "2^-value", "1/value"):
        raise StudyError(f"{path}: Knob size must be value, 2^-value or 1/value")

    knobs = parse_curve_knobs(study["Curve knobs"], path)
    rows, curves, refused = [], {}, []
    for label, curve, own_reference in parse_curves(study["Curves"]):
        reference = None
        if reference_settings or own_reference:
            reference = runner.run(scene, base + curve + reference_settings + own_reference)
        entry, settings, rule = curve_knob(study, label, values, knobs)
        for value, knob in settings:
            result = runner.run(scene, base + curve + [knob])
            if result is None:
                print(f"{name}: {label or 'run'} {entry} = {value}: refused, "
                      "above the explicit stability limit", flush=True)
                refused.append((label, value))
                continue
            error = measure(study["Error"], result, reference)
            s = result["summary"]
            row = {"curve": label, "knob": value, "knob entry": entry,
                   "step size": step_size(rule, value),
                   "error": error, "wall time": s["wall time"],
                   "steps": s["steps"], "work": work_of(s), "output": result["output"]}
            row.update({"time/" + k: v for k, v in s["timings"].items()})
            rows.append(row)
            curves.setdefault(label, []).append(row)
            print(f"{name}: {label or 'run'} {entry} = {value}: error "
                  f"{error:.3e}, {s['wall time']:.3f} s", flush=True)

    for points in curves.values():  # coarse to fine, whatever the knob
        points.sort(key=lambda p: -p["step size"])
    result = {"study": name, "title": study["Title"], "quick": args.quick,
              "error": study["Error"], "knob": study["Knob"], "curves": {},
              "refused (above the stability limit)": refused}
    for label, points in curves.items():
        pairs = [math.log(a["error"] / b["error"]) / math.log(a["step size"] / b["step size"])
                 if a["error"] > 0 and b["error"] > 0 else None
                 for a, b in zip(points, points[1:])]
        result["curves"][label] = {
            "fitted order": fitted_order([(p["step size"], p["error"]) for p in points]),
            "pairwise orders": pairs}
    if study["Curves are"] not in ("methods", "cases"):
        raise StudyError(f"{path}: Curves are must be 'methods' (pick the cheapest "
                         "run of any curve) or 'cases' (one knob value for all)")
    if study["Tolerance"]:
        tolerance = float(study["Tolerance"])
        cost = cost_key(study)
        within = [r for r in rows if r["error"] <= tolerance]
        finest = max(rows, key=lambda r: (r[cost], r["wall time"]))
        result["tolerance"] = tolerance
        if study["Curves are"] == "cases":
            # Curves are problems (loads, say), not methods: a knob value
            # qualifies only if every curve is within the tolerance there,
            # and it costs what its dearest curve costs.
            within = []
            for value in values:
                runs = [r for r in rows if r["knob"] == value]
                if runs and len(runs) == len(curves) and \
                        all(r["error"] <= tolerance for r in runs):
                    worst = max(runs, key=lambda r: (r[cost], r["wall time"]))
                    within.append(dict(worst, curve="every curve"))
            finest = dict(finest, curve="every curve")
        if within:
            best = min(within, key=lambda r: (r[cost], r["wall time"]))
            keys = ("curve", "knob", "knob entry", "error", "wall time")
            result["cheapest within tolerance"] = dict({k: best[k] for k in keys},
                                                       cost=best[cost])
            result["most expensive run"] = dict({k: finest[k] for k in keys},
                                                cost=finest[cost])
            result["cost"] = study["Cost"]

    keys = list(rows[0].keys())
    for r in rows:
        keys += [k for k in r if k not in keys]
    lines = [",".join(keys)] + [",".join(str(r.get(k, "")) for k in keys) for r in rows]
    write_text(os.path.join(work, "study.csv"), "\n".join(lines) + "\n")
    write_json(os.path.join(work, "study.json"), result)
    figure = os.path.join(work, "work_precision.png")
    plot(study, curves, figure, bool(knobs))
    failures = check(study, curves, result) if args.check else []
    return study, rows, curves, result, figure, failures


def plot(study, curves, path, own_knobs=False):
    """Error against the knob's step size (or, when curves sweep knobs of
    their own, against the deterministic work) and against wall time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for label, points in curves.items():
        ax.loglog([p["work"] if own_knobs else p["step size"] for p in points],
                  [p["error"] for p in points], "o-",
                  label=(f"{label}: {points[0]['knob entry']}" if own_knobs else label) or "run")
        bx.loglog([p["wall time"] for p in points], [p["error"] for p in points], "o-",
                  label=label or "run")
    if study["Tolerance"]:
        for a in (ax, bx):
            a.axhline(float(study["Tolerance"]), color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("work: node-steps (+ field DoF-steps, solver iterations)" if own_knobs
                  else study["Knob label"] or study["Knob"])
    bx.set_xlabel("wall time of the run [s] (set-up excluded)")
    for a in (ax, bx):
        a.set_ylabel(study["Error label"] or study["Error"])
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=8)
    fig.suptitle(study["Title"], fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


def work_of(summary):
    """The deterministic cost of a run (summary.json "work"): node-steps
    over every sub-step, plus field DoF-steps, plus the field's solver
    iterations times its DoFs."""
    work = summary.get("work", {})
    dofs = summary.get("observables", {}).get("field_dofs", 0)
    return (work.get("node-steps", 0) + work.get("field DoF-steps", 0)
            + dofs * work.get("field solver iterations", 0))


def cost_key(study):
    """The row key of Study/Cost: 'wall time', 'steps' or 'timing PART'."""
    cost = study["Cost"]
    if cost in ("wall time", "steps"):
        return cost
    if cost.startswith("timing "):
        return "time/" + cost[len("timing "):]
    raise StudyError(f"{study['name']}: Cost must be 'wall time', 'steps' or "
                     f"'timing PART' (a summary.json timing), not '{cost}'")


def check(study, curves, result):
    """The quick study's assertions: the error falls as the cost rises, and
    the observed order is the expected one."""
    failures = []
    expected = parse_orders(study["Expected orders"], study["name"])
    tolerance = float(study["Order tolerance"])
    for label, points in curves.items():
        errors = [p["error"] for p in points]
        if not all(b < a for a, b in zip(errors, errors[1:])):
            failures.append(f"{label}: the error does not fall along the knob: {errors}")
        # The cost that must rise is the deterministic work (node-steps,
        # field DoF-steps, solver iterations), never wall time: a loaded
        # machine would make such a test flaky.
        if not points[-1]["work"] > points[0]["work"]:
            failures.append(f"{label}: the finest run's work ({points[-1]['work']:.4g} "
                            f"node-steps + DoF-steps + solver iterations) is not more than "
                            f"the coarsest's ({points[0]['work']:.4g})")
        if label in expected:
            order = result["curves"][label]["fitted order"]
            target, at_least = expected[label]
            if order is None or (order < target - tolerance if at_least
                                 else abs(order - target) > tolerance):
                failures.append(f"{label}: observed order {order} is not "
                                f"{'>= ' if at_least else ''}{target} ± {tolerance}")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="+")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--cello", default=os.environ.get("CELLO") or
                        os.path.join(HERE, "..", "build", "cello"))
    parser.add_argument("--output", default=os.path.join(HERE, "..", "output", "studies"))
    parser.add_argument("--doc")
    parser.add_argument("--reuse", action="store_true",
                        help="take runs of an earlier call with the same settings as they are")
    parser.add_argument("--validate", action="store_true",
                        help="check the study files and their scenes; run nothing")
    args = parser.parse_args()
    done, failures = [], []
    try:
        for path in args.studies:
            if args.validate:
                validate_study(path, args)
                continue
            outcome = run_study(path, args)
            done.append(outcome)
            failures += [f"{outcome[0]['name']}: {f}" for f in outcome[5]]
            for label, c in outcome[3]["curves"].items():
                order = c["fitted order"]
                print(f"{outcome[0]['name']}: {label or 'run'}: fitted order "
                      f"{'—' if order is None else f'{order:.2f}'}")
    except StudyError as e:
        sys.exit(f"study.py: {e}")
    if args.doc:
        from accuracy_report import write_report
        write_report(done, args.doc)
    if failures:
        sys.exit("study.py: checks failed:\n  " + "\n  ".join(failures))


if __name__ == "__main__":
    main()
