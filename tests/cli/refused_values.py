#!/usr/bin/python3
# ctest: doc.refused_values --cases @BAD@ --check @SOURCE@/doc/stability.md
# labels: unit
"""The table "Values that are refused, and why" of doc/stability.md, made
from the bad-input cases that test it: the cases of CASES_DIR (tests/cli/bad:
its scene files and its cases/*.case; the format is described in
tests/tests_from_files.cmake) with a '# table row:' and a '# why:' line, in
the order of their rows. So the table cannot go stale: --check fails when
the doc's table is not the one the cases give.

These are the values the patterns allow that would do harm, each refused at
its cause (issue: every value cello accepts runs safely).

usage: refused_values.py --cases CASES_DIR (--check DOC | --write DOC)
"""
import argparse
import glob
import os
import re
import shlex
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

BEGIN = "<!-- refused values: made by tests/cli/refused_values.py --write; do not edit -->"
END = "<!-- end of refused values -->"

parser = argparse.ArgumentParser()
parser.add_argument("--cases", required=True)
group = parser.add_mutually_exclusive_group(required=True)
group.add_argument("--check")
group.add_argument("--write")
args = parser.parse_args()


def expand(word):
    """A placeholder as the doc shows it: paths from the top of the source
    tree, a repeated character as its first three and its length."""
    word = word.replace("@SOURCE@", ".").replace("@BAD@", "tests/cli/bad")
    word = re.sub(r"@REPEAT:(.):(\d+)@",
                  lambda m: f"{m.group(1) * 3}… ({m.group(2)} characters)", word)
    return word.replace("./", "", 1) if word.startswith("./") else word


def cases(directory):
    files = sorted(glob.glob(os.path.join(directory, "*.prm"))) + \
        sorted(glob.glob(os.path.join(directory, "cases", "*.case")))
    rows, problems = [], []
    for path in files:
        for case in testing.metadata(path, "case"):
            name = case["case"]
            if ("table row" in case) != ("why" in case):
                problems.append(f"{path}: {name} needs both a '# table row:' and a '# why:' line")
                continue
            if "why" not in case:
                continue
            arguments = case.get("arguments")
            if arguments is None:
                arguments = "@BAD@/" + os.path.basename(path)
            command = [expand(w) for w in shlex.split(arguments)]
            shown = " ".join(f'"{w}"' if " " in w else w for w in command)
            short = name.split(".", 1)[1] if "." in name else name
            rows.append((float(case["table row"]), path, short.replace("_", " "), shown,
                         expand(case["error"]), case["why"]))
    numbers = [r[0] for r in rows]
    twice = sorted({n for n in numbers if numbers.count(n) > 1})
    if twice:
        problems.append(f"table rows given twice: {', '.join(f'{n:g}' for n in twice)}")
    if problems:
        sys.exit("\n".join(problems))
    return [r[2:] for r in sorted(rows)]


def table(rows):
    def cell(text):
        return text.replace("|", "\\|")
    lines = [BEGIN, "",
             "| case | `cello` … | refused with (part of the one line) | why |",
             "|---|---|---|---|"]
    lines += [f"| {cell(n)} | `{cell(c)}` | {cell(f)} | {cell(w)} |" for n, c, f, w in rows]
    return "\n".join(lines + ["", END])


generated = table(cases(args.cases))
doc_path = args.check or args.write
doc = open(doc_path, encoding="utf-8").read()
if BEGIN not in doc or END not in doc:
    sys.exit(f"{doc_path}: no table between '{BEGIN}' and '{END}'")
before, rest = doc.split(BEGIN, 1)
current, after = rest.split(END, 1)
if args.write:
    with open(doc_path, "w", encoding="utf-8") as f:
        f.write(before + generated + after)
    print(f"{doc_path}: table of {generated.count(chr(10)) - 4} refused values written")
elif BEGIN + current + END != generated:
    sys.exit(f"FAILED: {doc_path}: the table of refused values is not the one "
             f"{args.cases} gives; regenerate it with\n  /usr/bin/python3 "
             f"tests/cli/refused_values.py --cases {args.cases} --write {doc_path}")
else:
    print(f"{doc_path}: the table of refused values matches {args.cases}")
