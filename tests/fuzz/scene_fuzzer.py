#!/usr/bin/python3
# The long mode is the same script with --scenes 5000 (doc/stability.md).
# ctest: fuzz.scenes --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/fuzz-work/scenes --scenes 200 --seed 1
# labels: fuzz
# run serial
"""A property test of the parameter schema: every value cello accepts runs
safely. Scenes are drawn (seeded, reproducible) from the declarations
themselves (`cello --print-parameters json`: every entry's pattern and
range) as mutations of the shipped scenes — one to four entries set to
extreme but allowed values (the ends of a range, 0, 1e-300, 1e300,
empty and huge lists, long and non-ASCII text, and text that is not text:
bytes that are not UTF-8, control characters, a '\\' that joins the next
line) — and as scenes made from
scratch (random effects, integrator and field, random entries in their
sections); the regression corpus (the cases of the issue that asked for
this) comes first.

Each scene is first checked (`cello --check`), then run for at most
--steps steps (`--max-steps`), both under a wall-time limit (--time-limit,
and for the run also what the scene's size legitimately costs in those
steps: run_time_limit) and an RSS limit (polled). It fails on:
- a hang (the wall-time limit) or memory beyond the limit;
- a crash: a signal, or exit status 3 (an internal error);
- a sanitizer report (with a cello built with -DCELLO_SANITIZE=ON);
- a check or run that prints an error without a location (file:line, a
  --set, an option, a default, or the step of a stopped run) or on more
  than one line;
- a run that says "completed" with fewer steps than End time / Time step,
  or "step limit" with another number than asked.
Exit status 1 (refused) and 2 (the run stopped, with a located message
and summary.json "failed") are allowed outcomes: values may be legal and
still impossible to integrate.

usage: scene_fuzzer.py --cello EXE --prms DIR --output DIR [--scenes N]
                       [--seed S] [--steps K] [--time-limit T]
                       [--rss-limit GB] [--workers W] [--report FILE]

--report writes a JSON summary (scenes tried, outcomes, the longest run,
the largest peak RSS) for doc/stability.md.
"""
import concurrent.futures
import glob
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prms", "output")
parser.add_argument("--scenes", type=int, default=250)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--steps", type=int, default=20)
parser.add_argument("--time-limit", type=float, default=180)
parser.add_argument("--rss-limit", type=float, default=3.0, help="GB")
parser.add_argument("--run-budget", type=float, default=600,
                    help="s: a scene whose size allows a longer run (its "
                    "time limit) is checked (--check) but not run")
parser.add_argument("--workers", type=int, default=2)
parser.add_argument("--report")
args = parser.parse_args()

os.makedirs(args.output, exist_ok=True)
SCHEMA = json.loads(subprocess.run([args.cello, "--print-parameters", "json"],
                                   check=True, capture_output=True, text=True).stdout)
SHIPPED = sorted(glob.glob(os.path.join(args.prms, "*.prm")))
# The memory limit the scenes run under: the estimate must refuse what
# would not fit in it, and the process must stay within 1.5 times it.
MEMORY_LIMIT_GB = args.rss_limit / 1.5

# The regression corpus: (shipped scene, overrides).
CORPUS = [
    ("demo.prm", ["Scene/Output interval=1e-30"]),
    ("demo.prm", ["Scene/End time=1e30"]),
    ("demo.prm", ["Scene/Time step=5e-20", "Scene/End time=1"]),
    ("demo.prm", ["Scene/Output interval=0.0000015"]),
    ("field-point-source.prm", ["Field/Diffusion/Refinement=14"]),
    ("aggregation-fixed.prm", ["Cells/Number of cells=10000000"]),
    ("aggregation-fixed.prm", ["Cells/Placement=lattice", "Cells/Spacing=1",
                               "Cells/Clump cells=0"]),
    ("aggregation-fixed.prm", ["Field/Type=none"]),
    ("demo.prm", ["Scene/Name=" + "n" * 300]),
    ("demo.prm", ["Scene/End time=" + "1" * 100000]),
    ("demo.prm", ["Cells/Mesh=does-not-exist.off"]),
    ("field-point-source.prm", ["Scene/End time=1e12", "Scene/Time step=1e12",
                                "Scene/Output interval=10",
                                "Field/Diffusion/Time scheme=implicit Euler"]),
    ("field-point-source.prm", ["Scene/End time=1e12", "Scene/Time step=1e12",
                                "Scene/Output interval=1e12",
                                "Field/Diffusion/Time scheme=implicit Euler"]),
    ("field-point-source.prm", ["Field/Source rate=1.6e299"]),
    ("aggregation-diffusion.prm", ["Field/Decay rate=5e299"]),
    ("population-100k.prm", ["Chemotaxis/Sensitivity=1.59767792788182e+299",
                             "Contact/Distance=4.0564006654813716e+299",
                             "Field/Diffusion/Initial condition=gaussian"]),
    ("aggregation-fixed.prm", ["Contact/Distance=1e300"]),
]


ENTRIES = testing.schema_entries(SCHEMA)
NUMBER = r"(-?MAX_DOUBLE|-?[0-9.eE+-]+)"


def bound(text):
    return {"MAX_DOUBLE": 1.7e308, "-MAX_DOUBLE": -1.7e308}.get(text, None) or float(text)


def draw_real(lo, hi, rng):
    candidates = [lo, hi, 0.0, 1e-300, 1e-12, 1e-3, 1.0, 3.0, 1e3, 1e12, 1e300, -1.0, -1e300]
    candidates = [c for c in candidates if lo <= c <= hi]
    if rng.random() < 0.5 and candidates:
        return rng.choice(candidates)
    if lo > 0 and hi / lo > 1e3:
        return math.exp(rng.uniform(math.log(lo), math.log(min(hi, 1e300))))
    return rng.uniform(max(lo, -1e300), min(hi, 1e300))


def draw_value(description, rng):
    """A value the pattern allows, biased to its extremes."""
    d = description
    m = re.match(r"\[Double " + NUMBER + r"\.\.\." + NUMBER, d)
    if m:
        return repr(draw_real(bound(m.group(1)), bound(m.group(2)), rng))
    m = re.match(r"\[Integer range (-?\d+)\.\.\.(-?\d+)", d)
    if m:
        lo, hi = int(m.group(1)), int(m.group(2))
        return str(rng.choice([lo, hi, lo + 1, min(hi, lo + 10), rng.randint(lo, hi)]))
    if d.startswith("[Bool]"):
        return rng.choice(["true", "false"])
    m = re.match(r"\[Selection (.*) \]", d)
    if m:
        return rng.choice(m.group(1).split("|"))
    m = re.match(r"\[MultipleSelection (.*) \]", d)
    if m:
        options = m.group(1).split("|")
        return ", ".join(rng.sample(options, rng.randint(0, min(len(options), 5))))
    m = re.match(r"\[List of <(.*)> of length (\d+)\.\.\.(\d+)", d)
    if m:
        inner, lo, hi = m.group(1), int(m.group(2)), int(m.group(3))
        n = rng.choice([lo, min(hi, lo + 1), min(hi, 3), min(hi, 64)])
        return ", ".join(draw_value(inner, rng) for _ in range(n))
    # Anything: text.
    # (And what text must not hold: a byte that is not UTF-8, control
    # characters C0 and C1, a '\\' that would join the next line.)
    return rng.choice(["", "x", "A, B", "ü∂ Ω", "a" * 300, "/nonexistent/path",
                       "icosahedron", "icosphere 9", "A A 1; B B 1", "nodes 0 1 2",
                       "lowest 3 along z", "1e300", "nan", "H\udce9non", "\x1b[2Jx",
                       "a\tb", "a\u0085b", "joined \\"])


def mutation(rng):
    prm = rng.choice(SHIPPED)
    sets = []
    for _ in range(rng.randint(1, 4)):
        path, declaration = rng.choice(ENTRIES)
        sets.append(f"{path}={draw_value(declaration['pattern_description'], rng)}")
    return os.path.basename(prm), sets


def from_scratch(rng, index):
    """A scene file made of random choices and random entries."""
    effects = [e for e in ENTRIES if e[0] == "Scene/Effects"][0][1]
    integrators = [e for e in ENTRIES if e[0] == "Scene/Integrator"][0][1]
    fields = [e for e in ENTRIES if e[0] == "Field/Type"][0][1]
    chosen = {"Scene/Effects": draw_value(effects["pattern_description"], rng),
              "Scene/Integrator": draw_value(integrators["pattern_description"], rng),
              "Field/Type": draw_value(fields["pattern_description"], rng),
              "Scene/End time": "0.01", "Scene/Time step": "0.001",
              "Scene/Time step control": "substep"}
    for _ in range(rng.randint(2, 8)):
        path, declaration = rng.choice(ENTRIES)
        if path not in chosen:
            chosen[path] = draw_value(declaration["pattern_description"], rng)
    lines, open_path = [], []
    for path, value in sorted(chosen.items()):
        *sections, entry = path.split("/")
        while open_path and open_path != sections[:len(open_path)]:
            lines.append("end")
            open_path.pop()
        for s in sections[len(open_path):]:
            lines.append(f"subsection {s}")
            open_path.append(s)
        lines.append(f"set {entry} = {value}")
    lines += ["end"] * len(open_path)
    path = os.path.join(args.output, f"scratch-{index:05d}.prm")
    with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
        f.write("\n".join(lines) + "\n")
    return path, []


LOCATED = re.compile(r"(\.prm:\d+|--set |--\w|\(default value\)|: entry '|\.(off|obj|ply|stl|msh)\b|"
                     r"step \d+ \(t = |field step from t = |cannot open|no scene)")


# A cello built with -DCELLO_SANITIZE=ON reports here (and exits non-zero).
SANITIZER = re.compile(r"(AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|"
                       r"runtime error: .*)")


# OpenMPI and PETSc keep what they allocate until exit: leaks are not
# cello's to report (set ASAN_OPTIONS to override).
ENVIRONMENT = dict(os.environ)
ENVIRONMENT.setdefault("ASAN_OPTIONS", "detect_leaks=0")


def run(command, limit_s, limit_bytes):
    """(exit status or -signal, stdout, stderr, seconds, peak RSS bytes,
    why it was stopped or '')."""
    start = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, errors="replace", env=ENVIRONMENT)
    peak, stopped = 0, ""
    status_file = f"/proc/{process.pid}/status"
    while process.poll() is None:
        try:
            for line in open(status_file):
                if line.startswith("VmRSS:"):
                    peak = max(peak, int(line.split()[1]) * 1024)
        except OSError:
            pass
        if peak > limit_bytes:
            stopped = f"RSS {peak / 1e9:.2f} GB beyond the limit"
        elif time.monotonic() - start > limit_s:
            stopped = f"still running after {limit_s:g} s"
        if stopped:
            process.kill()
            break
        time.sleep(0.05)
    out, err = process.communicate()
    return process.returncode, out, err, time.monotonic() - start, peak, stopped


def judge(name, command, status, err, stopped, what):
    """Problems of one cello call."""
    if stopped:
        return [f"{name}: {what} {stopped}: {' '.join(command)}"]
    if SANITIZER.search(err):
        return [f"{name}: {what} sanitizer report: {SANITIZER.search(err).group(0)} "
                f"{err.strip()[:400]!r}"]
    if status < 0:
        return [f"{name}: {what} killed by signal {-status}: {' '.join(command)}"]
    if status not in (0, 1, 2):
        return [f"{name}: {what} exit status {status}: {err.strip()[-300:]}"]
    lines = [l for l in err.splitlines() if l and not l.startswith("cello: note:")]
    if status in (1, 2):
        if len(lines) != 1 or not LOCATED.search(lines[0]):
            return [f"{name}: {what} exit {status} without one located line: "
                    f"{err.strip()[:400]!r}"]
    return []


def expected_steps(directory):
    values = {}
    for line in open(os.path.join(directory, "parameters.prm")):
        m = re.match(r"\s*set (End time|Time step)\s*=\s*([^#]+)", line)
        if m:
            values.setdefault(m.group(1), float(m.group(2)))
    end, dt = values["End time"], values["Time step"]
    return math.ceil(end / dt - 1e-9) if end > 0 else 0


def run_time_limit(check_output):
    """The wall-time limit of a run: --time-limit, plus what the scene's
    size can legitimately cost in --steps steps (from the node-steps per
    step and field DoFs --check reports, at generous rates: 1e5
    node-steps/s, 2e4 DoF-steps/s (a Jacobi-CG solve on a million DoFs
    takes hundreds of iterations a step) and the field's set-up at 2e4
    DoFs/s). A hang is a run far slower than its size, not a large run.
    A quasi-static scene's node-steps are a bound (Static/Maximum
    iterations per load step)."""
    nodes = re.search(r"(\d+) nodes, (\d+) steps;", check_output)
    work = re.search(r"(?:up to )?([0-9.e+]+) node-steps", check_output)
    dofs = re.search(r"\(([0-9.e+]+) DoFs\)", check_output)
    n_nodes = float(nodes.group(1)) if nodes else 0.0
    n_steps = float(nodes.group(2)) if nodes else 0.0
    per_step = float(work.group(1)) / n_steps if work and n_steps > 0 else n_nodes
    dofs = float(dofs.group(1)) if dofs else 0.0
    return args.time_limit + args.steps * (per_step / 1e5 + dofs / 2e4) + dofs / 2e4


def one(index, prm, sets):
    name = f"scene {index} ({os.path.basename(prm)} {sets})"
    common = ["--set", f"Scene/Memory limit={MEMORY_LIMIT_GB:g}"]
    for s in sets:
        common += ["--set", s]
    limit_bytes = args.rss_limit * 1e9
    check = [args.cello, "--check", prm] + common
    status, check_out, err, seconds, peak, stopped = run(check, args.time_limit, limit_bytes)
    result = {"index": index, "scene": os.path.basename(prm), "sets": sets,
              "check status": status, "seconds": seconds, "peak": peak}
    problems = judge(name, check, status, err, stopped, "--check")
    if problems or status != 0:
        result["problems"] = problems
        return result
    out = os.path.join(args.output, f"run-{index:05d}")
    command = [args.cello, prm, "--quiet", "--output", out, "--max-steps",
               str(args.steps), "--set", "Output/VTK=false", "--set", "Output/Postprocess="] + common
    limit = run_time_limit(check_out)
    if limit > args.run_budget:
        # Accepted and estimated, but larger than the fuzzer can afford
        # to run (a quasi-static scene of 400,000 nodes may relax for
        # days): counted, not run.
        result["status"] = "beyond the run budget"
        result["problems"] = problems
        return result
    status, _, err, seconds, peak, stopped = run(command, limit, limit_bytes)
    result.update({"run status": status, "seconds": seconds + result["seconds"],
                   "peak": max(peak, result["peak"])})
    problems = judge(name, command, status, err, stopped, "run")
    if not problems and status in (0, 2):
        summary_path = os.path.join(out, "summary.json")
        if not os.path.exists(summary_path):
            problems.append(f"{name}: exit {status} but no summary.json")
        else:
            summary = json.load(open(summary_path))
            steps = summary["steps"]
            if summary["status"] == "completed" and steps != expected_steps(out):
                problems.append(f"{name}: 'completed' after {steps} of "
                                f"{expected_steps(out)} steps")
            if summary["status"] == "step limit" and steps != args.steps:
                problems.append(f"{name}: 'step limit' after {steps} steps, not {args.steps}")
            if status == 2 and summary["status"] != "failed":
                problems.append(f"{name}: exit 2 with status {summary['status']}")
            result["status"] = summary["status"]
    result["problems"] = problems
    if not problems:
        shutil.rmtree(out, ignore_errors=True)
    return result


rng = random.Random(args.seed)
jobs = [(os.path.join(args.prms, prm), sets) for prm, sets in CORPUS]
while len(jobs) < args.scenes:
    if rng.random() < 0.8:
        prm, sets = mutation(rng)
        jobs.append((os.path.join(args.prms, prm), sets))
    else:
        jobs.append(from_scratch(rng, len(jobs)))

with concurrent.futures.ThreadPoolExecutor(args.workers) as pool:
    results = list(pool.map(lambda j: one(j[0], *j[1]), enumerate(jobs)))

problems = [p for r in results for p in r["problems"]]
outcomes = {}
for r in results:
    key = ("refused" if r["check status"] == 1 else
           "not run: beyond the run budget" if r.get("status") == "beyond the run budget" else
           f"run: {r.get('status', 'exit ' + str(r.get('run status')))}")
    outcomes[key] = outcomes.get(key, 0) + 1
longest = max(results, key=lambda r: r["seconds"])
largest = max(results, key=lambda r: r["peak"])
report = {"scenes": len(results), "seed": args.seed, "steps": args.steps,
          "outcomes": outcomes, "failures": len(problems),
          "longest": {"seconds": round(longest["seconds"], 2), "scene": longest["scene"],
                      "sets": longest["sets"]},
          "largest peak RSS": {"bytes": largest["peak"], "scene": largest["scene"],
                               "sets": largest["sets"]}}
print(json.dumps(report, indent=2, ensure_ascii=False))
if args.report:
    with open(args.report + ".tmp", "w") as f:
        json.dump(report, f, indent=2, ensure_ascii=False)
    os.replace(args.report + ".tmp", args.report)
if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems[:50]))
print("ok")
