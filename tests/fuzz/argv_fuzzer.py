#!/usr/bin/python3
# The long mode is the same script with --cases 3000 (doc/stability.md).
# ctest: fuzz.command_line --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/fuzz-work/argv --cases 250 --seed 1
#   --corpus @SOURCE@/tests/fuzz/corpus/argv
# labels: fuzz
# run serial
"""A property test of the command line, beside the schema's (scene_fuzzer.py):
every argument list cello is given either runs or is refused cleanly, and a
refused one writes nothing.

Argument lists are drawn (seeded, reproducible) from cello's options in any
order and number, each with a value from the schema (entries and values of
`cello --print-parameters json`) or a mutation of one: missing, empty,
repeated, `--opt=value` and `--opt value`, signs, blanks, exponents, numbers
beyond any counter, long, non-ASCII and control-character text, bytes that
are not UTF-8, and paths to what cello must not take (a directory, a device,
a missing file, a folder of another's files, a run folder, a loose or a
foreign checkpoint). The corpus (tests/fuzz/corpus/argv/*.json: every case
that ever failed) comes first.

Each call runs in a sandbox folder with a time limit. It fails on:
- a signal, a hang (the time limit), or exit status 3 (an internal error)
  or any status other than 0, 1 (refused), 2 (the run stopped) and 4;
- a refusal (status 1) whose message is not one 'cello: error:' line that
  names what it refuses (an option, a file, an entry), the usage lines
  after it excepted;
- a refusal that wrote, removed or changed any file in the sandbox;
- any call that changed a file of the folder of another's files (what
  cello never touches) or an input file.

usage: argv_fuzzer.py --cello EXE --prms DIR --output DIR [--cases N]
                      [--seed S] [--corpus DIR] [--time-limit T]
                      [--report FILE]
"""
import hashlib
import json
import os
import random
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prms", "output")
parser.add_argument("--cases", type=int, default=250)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--corpus")
parser.add_argument("--time-limit", type=float, default=60)
parser.add_argument("--report")
args = parser.parse_args()

work = os.path.abspath(args.output)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
SCHEMA = json.loads(subprocess.run([args.cello, "--print-parameters", "json"], check=True,
                                   capture_output=True, text=True).stdout)


ENTRIES = testing.schema_entries(SCHEMA)

# The fixtures, named by the words the corpus uses for them.
fixtures = os.path.join(work, "fixtures")
os.makedirs(fixtures)
scene = os.path.join(fixtures, "tiny.prm")
# The demo scene for a few steps (a run is a fraction of a second).
open(scene, "w").write(f"include {os.path.join(os.path.abspath(args.prms), 'demo.prm')}\n"
                       "subsection Scene\n  set End time = 5e-6\n  set Output interval = 2e-6\n"
                       "end\nsubsection Output\n  set Checkpoint interval = 2e-6\nend\n")
run_folder = os.path.join(fixtures, "run")
subprocess.run([args.cello, scene, "--quiet", "--output", run_folder], check=True,
               capture_output=True)
checkpoint = sorted(os.path.join(run_folder, "checkpoints", f)
                    for f in os.listdir(os.path.join(run_folder, "checkpoints")))[0]
loose = os.path.join(fixtures, "loose.h5")
shutil.copy(checkpoint, loose)
theirs = os.path.join(fixtures, "theirs")
os.makedirs(os.path.join(theirs, "failure"))
open(os.path.join(theirs, "thesis.doc"), "w").write("years of work")
open(os.path.join(theirs, "failure", "notes.txt"), "w").write("notes")
data = os.path.join(fixtures, "data.csv")
open(data, "w").write("load,observable\n0,0\n1,1\n")
PATHS = {"SCENE": scene, "RUN": run_folder, "CHECKPOINT": checkpoint, "LOOSE": loose,
         "THEIRS": theirs, "DATA": data, "FIXTURES": fixtures, "MISSING": "no/such/file.prm",
         "DEVICE": "/dev/zero", "NULL": "/dev/null", "PROC": "/proc/cello-out",
         "ROOT": "/"}


def digest(path):
    if os.path.islink(path):
        return "link:" + os.readlink(path)
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def tree(folder):
    state = {}
    for d, dirs, files in os.walk(folder):
        for name in files:
            state[os.path.join(d, name)] = digest(os.path.join(d, name))
        for name in dirs:
            state[os.path.join(d, name) + "/"] = "folder"
    return state


PROTECTED = {p: digest(p) for p in [scene, data] + list(tree(theirs))
             if not p.endswith("/")}
# What the fixtures are before any case: a call that runs (a restart, a
# run into a fixture folder with --use-existing-folder) may change them,
# and the next case starts from this again.
pristine = os.path.join(work, "pristine-fixtures")
shutil.copytree(fixtures, pristine, symlinks=True)


def reset_fixtures():
    shutil.rmtree(fixtures)
    shutil.copytree(pristine, fixtures, symlinks=True)

OPTIONS = ["--set", "--output", "--quiet", "--threads", "--max-steps", "--restart",
           "--use-existing-folder", "--check", "--print-parameters",
           "--print-output-directory", "--help", "-h", "--version"]
TAKES = {"--set", "--output", "--threads", "--max-steps", "--restart"}
TEXT = ["", "=", "-", "--", "0", "1", "2", "-1", "+5", " 5", "5 ", "1e3", "0x10", "1.5",
        "99999999999999999999", "9" * 400, "細胞", "H\udce9non", "\x1b[2J", "a\tb",
        "x" * 5000, "prm", "json", "md", "yaml"]


def mutate(text, rng):
    choice = rng.random()
    if choice < 0.2:
        return rng.choice(TEXT)
    if choice < 0.3:
        return text + rng.choice(TEXT)
    if choice < 0.4:
        return text[: rng.randrange(len(text) + 1)]
    return text


def a_set_value(rng):
    path, declaration = rng.choice(ENTRIES)
    value = declaration.get("default_value", "")
    if rng.random() < 0.5:
        value = mutate(value, rng)
    if rng.random() < 0.1:
        path = mutate(path, rng)
    return f"{path}={value}" if rng.random() < 0.95 else path


def a_value(option, rng):
    if option == "--set":
        return a_set_value(rng)
    if option == "--threads":
        return rng.choice(["1", "2", "0", "1025", "-3", "two", ""] + TEXT)
    if option == "--max-steps":
        return rng.choice(["1", "3", "0", "1000000000000000", "1000000000000001", ""] + TEXT)
    if option == "--output":
        return rng.choice(["@OUT@", "@OUT@/nested", "THEIRS", "RUN", "FIXTURES", "DEVICE",
                           "NULL", "PROC", "SCENE", "ROOT", ".", "..", ""] + TEXT[:6])
    if option == "--restart":
        return rng.choice(["CHECKPOINT", "LOOSE", "SCENE", "MISSING", "DEVICE", "FIXTURES",
                           "DATA", ""])
    return rng.choice(TEXT)


def draw(rng):
    """An argument list in words (paths by their fixture names)."""
    words = []
    if rng.random() < 0.15:
        words.append("fit")
    if rng.random() < 0.75:
        words.append(rng.choice(["SCENE"] * 6 + ["MISSING", "DEVICE", "FIXTURES", "DATA",
                                                 "RUN", ""]))
    if words and words[0] == "fit" and rng.random() < 0.8:
        words.append(rng.choice(["DATA", "MISSING", "SCENE"]))
    for _ in range(rng.randint(0, 5)):
        option = rng.choice(OPTIONS + ["--set"] * 3 + ["--outptu", "--set=", "-", "--"])
        if option in TAKES:
            value = a_value(option, rng)
            form = rng.random()
            if form < 0.15:
                words.append(option)                    # its value missing (or the next word)
            elif form < 0.35:
                words.append(f"{option}={value}")
            else:
                words += [option, value]
        else:
            words.append(option)
    if rng.random() < 0.3:
        rng.shuffle(words)
    return words


def concrete(words, out):
    """The argument list as bytes (a word that is not UTF-8 stays so)."""
    result = []
    for w in words:
        w = PATHS.get(w, w).replace("@OUT@", out)
        for name, path in PATHS.items():
            w = w.replace(f"={name}", f"={path}")
        result.append(w.encode("utf-8", "surrogateescape"))
    return result


LOCATED = re.compile(r"(--[a-z]|unknown option|[A-Z][A-Za-z ]*/[A-Z]|\.prm\b|\.h5\b|\.csv\b|entry '|Scene/|no scene given|"
                     r"parameter file|argument|cello fit|checkpoint|cannot open)")
USAGE = re.compile(r"^(usage: cello|       cello )")


def judge(words, status, err, before, after):
    label = " ".join(repr(w) for w in words)[:300]
    if status is None:
        return [f"{label}: still running after {args.time_limit:g} s"]
    if status < 0:
        return [f"{label}: killed by signal {-status}"]
    if status not in (0, 1, 2, 4):
        return [f"{label}: exit status {status}: {err.strip()[-300:]!r}"]
    problems = []
    if status == 1:
        lines = [x for x in err.splitlines() if x and not x.startswith("cello: note:")
                 and not USAGE.match(x)]
        if len(lines) != 1 or not lines[0].startswith("cello: error: ") or \
                not LOCATED.search(lines[0]):
            problems.append(f"{label}: refused without one located line: {err.strip()[:400]!r}")
        changed = sorted(set(before.items()) ^ set(after.items()))
        if changed:
            problems.append(f"{label}: refused, yet changed {changed[:2]}")
    for path, value in PROTECTED.items():
        if not os.path.exists(path) or digest(path) != value:
            problems.append(f"{label}: changed {path}, which cello did not write")
            PROTECTED[path] = digest(path) if os.path.exists(path) else None
    return problems


corpus = []
if args.corpus and os.path.isdir(args.corpus):
    for name in sorted(os.listdir(args.corpus)):
        if name.endswith(".json"):
            corpus.append(json.load(open(os.path.join(args.corpus, name))))
rng = random.Random(args.seed)
cases = corpus + [draw(rng) for _ in range(args.cases)]
outcomes, failures = {}, []
for k, words in enumerate(cases):
    sandbox = os.path.join(work, "sandbox")
    shutil.rmtree(sandbox, ignore_errors=True)
    os.makedirs(sandbox)
    out = os.path.join(sandbox, f"out{k}")
    command = [args.cello.encode()] + concrete(words, out)
    before = {**tree(sandbox), **tree(fixtures)}
    try:
        result = subprocess.run(command, cwd=sandbox, capture_output=True,
                                timeout=args.time_limit)
        status, err = result.returncode, result.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        status, err = None, ""
    after = {**tree(sandbox), **tree(fixtures)}
    problems = judge(words, status, err, before, after)
    outcomes[str(status)] = outcomes.get(str(status), 0) + 1
    if problems:
        failures += problems
        if args.corpus:
            os.makedirs(args.corpus, exist_ok=True)
            digest_of_case = hashlib.sha256(json.dumps(words).encode()).hexdigest()[:12]
            with open(os.path.join(args.corpus, f"case-{digest_of_case}.json"), "w") as f:
                json.dump(words, f)
    if status != 1 and after != before:
        reset_fixtures()

print(f"argv fuzzer: {len(cases)} argument lists ({len(corpus)} from the corpus), "
      f"outcomes by exit status {dict(sorted(outcomes.items()))}, {len(failures)} problems")
if args.report:
    json.dump({"cases": len(cases), "corpus": len(corpus), "outcomes": outcomes,
               "problems": failures}, open(args.report, "w"), indent=2)
for problem in failures:
    testing.check(False, problem)
testing.finish("argv fuzzer")
