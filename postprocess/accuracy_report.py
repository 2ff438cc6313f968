"""doc/accuracy.md from the results of postprocess/study.py: one section per
study (its description, figure, table, observed orders and, where the
study names a tolerance, the recommended setting and what it saves)."""
import json
import os
import shutil

from output_files import write_text

COMMAND = ("/usr/bin/python3 postprocess/study.py --doc doc "
           "prms/studies/*.prm")


def setting(curve, knob_name, value):
    """'curve, Knob = value', or 'Knob = value' for a study of one curve."""
    return (f"{curve}, " if curve else "") + f"{knob_name} = {value}"


def knob_of(study, row):
    """The entry a row's knob sets: its curve's own, or Study/Knob."""
    return row.get("knob entry") or study["Knob"]


def saving(result):
    """How many times the dearest run costs the recommended one, in wall
    time, or in the study's own cost where wall time is mostly noise."""
    best, most = result["cheapest within tolerance"], result["most expensive run"]
    if result.get("cost", "wall time") == "wall time":
        return f"{most['wall time'] / best['wall time']:.1f}×"
    return f"{most['cost'] / best['cost']:.1f}× ({result['cost']})"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def per_simulated_minute(row):
    """Wall time per simulated minute, from the run's summary.json."""
    with open(os.path.join(row["output"], "summary.json")) as f:
        simulated = json.load(f)["simulated time"]
    return f"{60 * row['wall time'] / simulated:.3g}" if simulated > 0 else "—"


def constraint_share(row):
    if "time/constraints" not in row or not row["wall time"]:
        return "—"
    return f"{100 * row['time/constraints'] / row['wall time']:.0f} %"


def shipped(study, curves):
    """The row of the study that the shipped scene runs, if it has one."""
    label, _, value = study["Shipped setting"].rpartition(":")
    if study["Curves are"] == "cases":
        # The shipped knob value, at the curve where its error is largest.
        runs = [r for points in curves.values() for r in points
                if r["knob"] == value.strip()]
        return max(runs, key=lambda r: r["error"]) if runs else None
    for row in curves.get(label.strip(), []):
        if row["knob"] == value.strip():
            return row
    return None


def section(study, curves, result, figure, doc):
    name = study["name"]
    target = os.path.join(doc, "figures", f"study_{name}.png")
    shutil.copyfile(figure, target + ".tmp")
    os.replace(target + ".tmp", target)
    text = [f"## {study['Title']}", "", study["Description"], "",
            f"Study file: `prms/studies/{name}.prm`; error: {study['Error label'] or study['Error']}.",
            "", f"![{name}](figures/study_{name}.png)", ""]
    rows = []
    for label, points in curves.items():
        orders = [None] + result["curves"][label]["pairwise orders"]
        for p, q in zip(points, orders):
            knob = p["knob"] if study["Curve knobs"] == "" else f"{knob_of(study, p)} = {p['knob']}"
            rows.append((label or "—", knob, f"{p['error']:.3e}",
                         "—" if q is None else f"{q:.2f}", f"{p['wall time']:.3f}",
                         per_simulated_minute(p), constraint_share(p)))
    text += [table(["curve", study["Knob"] if study["Curve knobs"] == "" else "knob", "error", "order", "wall time [s]",
                    "per simulated minute [s]", "constraint share"], rows), ""]
    fitted = [f"{label or 'run'} {c['fitted order']:.2f}"
              for label, c in result["curves"].items() if c["fitted order"] is not None]
    if fitted:
        text += ["Fitted orders (least squares over the curve): " + ", ".join(fitted) + ".", ""]
    refused = result.get("refused (above the stability limit)", [])
    if refused:
        text += ["Refused as above the explicit stability limit: " +
                  ", ".join(f"{label} at {value}" for label, value in refused) + ".", ""]
    if "tolerance" in result:
        best = result.get("cheapest within tolerance")
        if best is None:
            text += [f"No run of this study reaches the tolerance {result['tolerance']:g}.", ""]
        else:
            most = result["most expensive run"]
            text += [f"**Recommended** at an error of at most {result['tolerance']:g}: "
                     f"{setting(best['curve'], knob_of(study, best), best['knob'])} "
                     f"(error {best['error']:.2e}, {best['wall time']:.3f} s). The dearest "
                     f"run of the study ({setting(most['curve'], knob_of(study, most), most['knob'])}: "
                     f"error {most['error']:.2e}) takes {most['wall time']:.3f} s; "
                     f"it costs {saving(result)} the recommended run."]
            ship = shipped(study, curves)
            if ship is not None:
                text += [f"The shipped `prms/{study['Shipped scene']}` runs "
                         f"{setting(ship['curve'], knob_of(study, ship), ship['knob'])}: error "
                         f"{ship['error']:.2e} in {ship['wall time']:.3f} s."]
            text += [""]
    return text


def write_report(done, doc):
    os.makedirs(os.path.join(doc, "figures"), exist_ok=True)
    text = ["# Accuracy and its cost", "",
            "Every figure and table on this page is regenerated by", "",
            f"    {COMMAND}", "",
            "(a few minutes; the runs go to `output/studies/`). Each study is a "
            "prm in `prms/studies/`: a base scene, the knob swept along each "
            "curve, the error measure and its reference. Wall times are the "
            "runs' own (summary.json: the time loop with its output, set-up "
            "excluded) on the 2-core VM, which varies by up to 30 % between "
            "runs. The ctest label `study` runs the quick variants "
            "(`--quick --check`): the error falls as the cost rises, and the "
            "observed orders are the expected ones.", ""]
    text += recommendations(done)
    for study, rows, curves, result, figure, _ in done:
        text += section(study, curves, result, figure, doc)
    write_text(os.path.join(doc, "accuracy.md"), "\n".join(text))
    print(f"wrote {os.path.join(doc, 'accuracy.md')}")


def recommendations(done):
    rows = []
    for study, rows_, curves, result, figure, _ in done:
        best = result.get("cheapest within tolerance")
        if not study["Shipped scene"] or best is None:
            continue
        most = result["most expensive run"]
        ship = shipped(study, curves)
        rows.append((f"`{study['Shipped scene']}`", f"{study['name']}",
                     f"{result['tolerance']:g}",
                     setting(best["curve"], knob_of(study, best), best["knob"]),
                     f"{best['wall time']:.3f}", f"{most['wall time']:.3f}",
                     saving(result),
                     "—" if ship is None else
                     setting(ship["curve"], knob_of(study, ship), ship["knob"]) +
                     f" ({ship['error']:.1e})"))
    if not rows:
        return []
    return ["## Recommended settings of the shipped scenes", "",
            "The cheapest run of each study within its tolerance (the knee of "
            "its work–precision curve), the dearest run of the same study and "
            "the time the recommendation saves; the last column is what the "
            "shipped scene runs, with its error.", "",
            table(["scene", "study", "tolerance", "recommended", "time [s]",
                   "finest [s]", "saves", "shipped (error)"], rows), ""]
