#!/usr/bin/python3
"""The table "Values that are refused, and why" of doc/stability.md, made
from the cases that test it (tests/cli/bad_input_cases.cmake, from the
comment "Values the patterns allow that would do harm" to the end; each
case has a '# why:' comment above it). So the table cannot go stale:
--check fails when the doc's table is not the one the cases give.

usage: refused_values.py --cases CMAKE_FILE (--check DOC | --write DOC)
"""
import argparse
import re
import sys

BEGIN = "<!-- refused values: made by tests/cli/refused_values.py --write; do not edit -->"
END = "<!-- end of refused values -->"

parser = argparse.ArgumentParser()
parser.add_argument("--cases", required=True)
group = parser.add_mutually_exclusive_group(required=True)
group.add_argument("--check")
group.add_argument("--write")
args = parser.parse_args()


def tokens(text):
    """CMake arguments: quoted strings (with \\" escapes) and bare words."""
    return [m.group(1).replace('\\"', '"') if m.group(1) is not None else m.group(2)
            for m in re.finditer(r'"((?:[^"\\]|\\.)*)"|([^\s"]+)', text)]


def cases(path):
    text = open(path, encoding="utf-8").read()
    start = text.index("# Values the patterns allow that would do harm")
    text = text[start:]
    variables = {"CMAKE_SOURCE_DIR": ".", "BAD": "tests/cli/bad"}
    for name, value in re.findall(r"^set\((\w+) (\S+)\)", text, re.M):
        variables[name] = value
    for char, count, name in re.findall(r'^string\(REPEAT "(.)" (\d+) (\w+)\)', text, re.M):
        variables[name] = f"{char * 3}… ({count} characters)"
    out = []
    pattern = re.compile(r"((?:^# why:.*\n)(?:^#  .*\n)*)^cello_bad_(input|output)\((\w+)\n"
                         r'((?:[^()"]|"(?:[^"\\]|\\.)*")*)\)', re.M)
    found = pattern.findall(text)
    calls = re.findall(r"^cello_bad_(?:input|output)\((\w+)", text, re.M)
    missing = sorted(set(calls) - {f[2] for f in found})
    if missing:
        sys.exit(f"{path}: no '# why:' comment above: {', '.join(missing)}")
    for why, _, name, body in found:
        why = " ".join(line.lstrip("#").strip() for line in why.splitlines())
        why = why[len("why:"):].strip()
        words = tokens(body)
        fragment, command = words[0], words[1:]

        def expand(word):
            for _ in range(3):
                word = re.sub(r"\$\{(\w+)\}", lambda m: variables.get(m.group(1), m.group(0)), word)
            return word.replace("./", "", 1) if word.startswith("./") else word
        command = [expand(w) for w in command]
        shown = " ".join(f'"{w}"' if " " in w else w for w in command)
        out.append((name.replace("_", " "), shown, expand(fragment), why))
    return out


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
