"""What cello's test scripts share. A script imports it from its own place:

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import testing  # noqa: E402

- parser / arguments: the common options (--cello, --mpirun, --prm,
  --prms, --mesh, --output), each required;
- run: run cello with its output captured, and fail with its stderr;
- mpi_environment, sets: the environment for mpirun, '--set' arguments;
- read_statistics, read_summary: statistics.csv and summary.json of a run;
- schema_entries: every entry of `cello --print-parameters json`;
- problems, check, finish: collect what is wrong, then fail with the list
  (or print "ok");
- metadata: the tests a file declares in its comment lines (the format is
  described in tests/tests_from_files.cmake, which registers them; this
  reader serves tests/cli/refused_values.py).

Importing it also puts postprocess/ on sys.path (vtk_surface and the other
readers the scripts use).
"""
import argparse
import csv
import json
import os
import re
import shlex
import subprocess
import sys

TESTS = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(TESTS)
POSTPROCESS = os.path.join(SOURCE, "postprocess")
if POSTPROCESS not in sys.path:
    sys.path.insert(1, POSTPROCESS)

OPTIONS = {
    "cello": "the cello executable",
    "mpirun": "the mpirun to start cello on several ranks",
    "prm": "the scene file",
    "prms": "the shipped prms/ folder",
    "mesh": "a gmsh mesh file (.msh)",
    "output": "the directory the runs write into",
}


def parser(*options):
    """An ArgumentParser with the common options named (each required),
    in the order given; the script adds its own."""
    result = argparse.ArgumentParser()
    for name in options:
        result.add_argument("--" + name, required=True, help=OPTIONS[name])
    return result


def arguments(*options):
    """The parsed command line of a script that takes only common options."""
    return parser(*options).parse_args()


def mpi_environment(oversubscribe=True):
    """os.environ with what Open MPI needs to run as root in a container
    (and, with oversubscribe, to start more ranks than cores)."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if oversubscribe:
        env["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    return env


def sets(settings):
    """['--set', s] for each 'Section/Entry=value' s."""
    return [a for s in settings for a in ("--set", s)]


def run(command, check=True, **kwargs):
    """Runs command (cello, or mpirun cello) with its output captured as
    text; when check and it fails, prints its stdout and stderr and exits
    naming the command. Returns the subprocess.CompletedProcess."""
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if check and result.returncode != 0:
        print(result.stdout, result.stderr)
        sys.exit(f"cello exited with {result.returncode}: {shlex.join(command)}")
    return result


def schema_entries(tree, path=""):
    """[(path, declaration)] of every entry of a `cello --print-parameters
    json` tree (the fuzzers draw from it)."""
    out = []
    for name, value in tree.items():
        full = f"{path}/{name}" if path else name
        if isinstance(value, dict) and "pattern_description" in value:
            out.append((full, value))
        elif isinstance(value, dict):
            out += schema_entries(value, full)
    return out


def read_statistics(directory):
    """The rows of DIRECTORY/statistics.csv, as dicts of strings."""
    with open(os.path.join(directory, "statistics.csv")) as f:
        return list(csv.DictReader(f))


def read_summary(directory):
    """DIRECTORY/summary.json."""
    with open(os.path.join(directory, "summary.json")) as f:
        return json.load(f)


problems = []


def check(condition, message):
    """Records message as a problem unless condition; returns condition."""
    if not condition:
        problems.append(message)
    return condition


def finish(title="FAILED", ok="ok"):
    """Exits with the problems recorded, one a line after 'TITLE:', or
    prints OK."""
    if problems:
        sys.exit(f"{title}:\n  " + "\n  ".join(problems))
    print(ok)


_KEY = re.compile(r"^# ([a-z][a-z ]*[a-z]): *(.*)$")
_FLAG = re.compile(r"^# ([a-z][a-z ]*[a-z])$")


def metadata(path, test_key):
    """The tests PATH declares: a list of dicts {key: value} (flags True,
    continued values joined with one space), one per TEST_KEY line ('ctest'
    in a script, whose metadata is its first comment lines; 'case' in a
    bad-input case, whose metadata is its last), each with the keys shared
    by the file's tests (those before its first test line) under its own."""
    lines = open(path, encoding="utf-8-sig", errors="replace").read().split("\n")
    block = []
    if test_key == "ctest":
        for i, line in enumerate(lines):
            if i == 0 and line.startswith("#!"):
                continue
            if not line.startswith("#"):
                break
            block.append(line)
    else:
        for line in lines:
            if line.startswith("#"):
                block.append(line)
            elif line.strip():
                block = []
    shared, tests, last = {}, [], None
    for line in block:
        continued = re.match(r"^#  +(.*)$", line)
        if continued and last is not None:
            last[0][last[1]] += " " + continued.group(1)
            continue
        key = _KEY.match(line)
        flag = _FLAG.match(line)
        if key:
            name, value = key.groups()
        elif flag:
            name, value = flag.group(1), True
        else:
            last = None  # a free comment
            continue
        if name == test_key:
            tests.append({})
        keys = tests[-1] if tests else shared
        keys[name] = value
        last = (keys, name)
    return [dict(shared, **own) for own in tests]
