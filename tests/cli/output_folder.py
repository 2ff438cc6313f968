#!/usr/bin/python3
# ctest: output_contract.folder_ownership --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/contract-output/folder-ownership
# labels: scene
"""cello only ever removes or overwrites files it wrote itself, and a
restart is the same run or it is refused (output/output_folder.h).

Every case compares the whole tree of the folders involved (each file's
bytes, by path) before and after: a refused command must change nothing
anywhere, an accepted one may change only what the manifest lists.

1. A folder of another's files (no cello-manifest.txt) is refused for a
   run, a --check and a fit, one 'cello: error:' line, exit 1, nothing
   written; --use-existing-folder writes beside them and removes or
   overwrites none, a second run there removes the first's files only.
2. A file no run wrote at a name a run writes (statistics.csv, a frame,
   a failure dump, a link in place of vtk/) is refused, with the option
   too, in a folder with or without a manifest.
3. A run in its own folder removes everything the earlier run listed
   (frames beyond its own, checkpoints, the failure dump, summary) and
   nothing else (notes, a plots/ folder); the manifest lists every file
   the run left.
   A user's files named like temporaries (summary.json.tmp) stay.
4. A manifest that names a path outside its folder is refused, and so is
   a run folder whose vtk/ became a link elsewhere, a folder in the
   manifest's place, a dangling link as the folder; output/<Scene/Name>
   that is a link out of output/ is refused at --check.
5. A scene file inside the folder where the run would replace it (a run's
   own parameters.prm) is refused.
6. Restarts: into another run's folder, after an input file (the mesh)
   was edited, with an End time or --max-steps before the checkpoint,
   from a checkpoint outside any run folder without --output, into a run
   folder that lost its statistics.csv: each
   refused, changing nothing. A copied run folder restarts in the copy
   (the original untouched) and a moved project restarts where it is now.

usage: output_folder.py --cello EXE --prms DIR --output DIR
"""
import hashlib
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prms", "output")
problems, check = testing.problems, testing.check
root = os.path.abspath(args.output)
shutil.rmtree(root, ignore_errors=True)
os.makedirs(root)
DEMO = os.path.join(args.prms, "demo.prm")
SHORT = ["--set", "Scene/End time=2e-4", "--set", "Scene/Output interval=5e-5"]
MANIFEST = "cello-manifest.txt"


def tree(*folders):
    """Every file under the folders (links as links), path -> digest."""
    state = {}
    for folder in folders:
        for d, dirs, files in os.walk(folder):
            for name in files + [x for x in dirs if os.path.islink(os.path.join(d, x))]:
                path = os.path.join(d, name)
                if os.path.islink(path):
                    state[path] = "link:" + os.readlink(path)
                else:
                    state[path] = hashlib.sha256(open(path, "rb").read()).hexdigest()
            for name in dirs:
                state.setdefault(os.path.join(d, name) + "/", "folder")
    return state


def cello(*arguments, cwd=None):
    return subprocess.run([args.cello, *arguments, "--quiet"], capture_output=True,
                          text=True, cwd=cwd)


def refused(label, arguments, expected, watched, cwd=None):
    """cello refuses with one error line containing `expected`, exit 1,
    and changes no file under `watched`."""
    before = tree(*watched)
    result = cello(*arguments, cwd=cwd)
    lines = [x for x in result.stderr.splitlines() if not x.startswith("cello: note:")]
    check(result.returncode == 1, f"{label}: exit {result.returncode}, not 1: {result.stderr.strip()}")
    check(len(lines) == 1 and lines[0].startswith("cello: error:") and expected in lines[0],
          f"{label}: expected one error line with {expected!r}, got {lines!r}")
    after = tree(*watched)
    changed = sorted(set(before.items()) ^ set(after.items()))
    check(not changed, f"{label}: the refused command changed {changed[:3]}")
    print(f"{label}: refused, nothing changed: {lines[0] if lines else ''}")


def listed(folder):
    lines = open(os.path.join(folder, MANIFEST)).read().splitlines()
    return {x.split(" ", 1)[1] for x in lines if x.startswith("file ")}


def run_ok(label, arguments, cwd=None):
    result = cello(*arguments, cwd=cwd)
    check(result.returncode == 0, f"{label}: exit {result.returncode}: {result.stderr.strip()}")
    return result


def files_of(folder):
    return {os.path.relpath(os.path.join(d, f), folder)
            for d, _, files in os.walk(folder) for f in files}


# 1. A stranger's folder.
stranger = os.path.join(root, "stranger")
os.makedirs(os.path.join(stranger, "failure"))
open(os.path.join(stranger, "thesis.doc"), "w").write("years of work")
open(os.path.join(stranger, "failure", "notes.txt"), "w").write("mine")
open(os.path.join(stranger, "draft.tmp"), "w").write("mine too")
for label, arguments in (("run", [DEMO, *SHORT]), ("--check", ["--check", DEMO])):
    refused(f"1. a folder of other files, {label}", [*arguments, "--output", stranger],
            "holds files no cello run wrote ('draft.tmp' and 2 more)", [stranger])
data = os.path.join(root, "fit-data.csv")
open(data, "w").write("load,observable\n1,2\n")
refused("1. a folder of other files, fit", ["fit", DEMO, data, "--output", stranger],
        "holds files no cello run wrote", [stranger])
theirs = tree(stranger)
run_ok("1. --use-existing-folder", [DEMO, *SHORT, "--output", stranger, "--use-existing-folder"])
after = tree(stranger)
check(all(after.get(p) == h for p, h in theirs.items()),
      "1. --use-existing-folder removed or changed a file cello did not write")
mine = listed(stranger)
check(files_of(stranger) - {MANIFEST} == mine | {"thesis.doc", "failure/notes.txt", "draft.tmp"},
      f"1. the manifest lists {sorted(mine)[:4]}..., the folder holds "
      f"{sorted(files_of(stranger))[:6]}...")
# A second run there (a manifest now) removes the first's files only.
run_ok("1. a second run", [DEMO, "--set", "Scene/End time=1e-4", "--set",
                           "Scene/Output interval=5e-5", "--output", stranger])
after = tree(stranger)
check(all(after.get(p) == h for p, h in theirs.items()),
      "1. the second run removed or changed a file cello did not write")
check(not (mine - listed(stranger)) & files_of(stranger),
      "1. the second run left files of the first that it did not list")
print("1. --use-existing-folder: the other files stay; the runs' own come and go")

# 2. A file no run wrote where a run writes.
# (In a run folder, at a name its manifest does not list: a file put at a
# listed name, statistics.csv, is taken for the run's own.)
for place in ("statistics.csv", "vtk/cells_00007.vtp", "failure/cells_failed.vtp",
              "checkpoints/checkpoint_000000000100.h5", "vtk"):
    for manifest in ((False,) if place == "statistics.csv" else (False, True)):
        folder = os.path.join(root, "taken", place.replace("/", "-") + ("-run" if manifest else ""))
        shutil.rmtree(folder, ignore_errors=True)
        if manifest:
            run_ok("2. set-up", [DEMO, *SHORT, "--output", folder])
        target = os.path.join(folder, place)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        if place == "vtk":  # a link where the frames go, to another folder
            shutil.rmtree(target, ignore_errors=True)
            os.makedirs(os.path.join(root, "taken", "frames-elsewhere"), exist_ok=True)
            os.symlink(os.path.join(root, "taken", "frames-elsewhere"), target)
        else:
            open(target, "w").write("not cello's")
        if not manifest:
            open(os.path.join(folder, "readme.txt"), "w").write("mine")
        arguments = [DEMO, *SHORT, "--output", folder]
        if not manifest:
            arguments.append("--use-existing-folder")
        refused(f"2. {place} not cello's ({'a run folder' if manifest else 'shared'})",
                arguments, f"holds '{place}', where a run writes",
                [folder, os.path.join(root, "taken", "frames-elsewhere")])

# 3. A run in its own folder: what the earlier run listed goes, nothing else.
own = os.path.join(root, "own")
run_ok("3. first run", [DEMO, "--output", own, "--set", "Scene/End time=5e-4", "--set",
                        "Scene/Output interval=5e-5", "--set", "Output/Checkpoint interval=1e-4"])
first = listed(own)
check(any(x.startswith("checkpoints/") for x in first), "3. the first run wrote no checkpoint")
os.makedirs(os.path.join(own, "plots"))
open(os.path.join(own, "plots", "figure.png"), "w").write("a plot")
open(os.path.join(own, "notes.txt"), "w").write("notes")
run_ok("3. second run", [DEMO, *SHORT, "--output", own])
second = listed(own)
left = files_of(own) - {MANIFEST}
check(left == second | {"plots/figure.png", "notes.txt"},
      f"3. after the second run the folder holds {sorted(left - second)} beside its own files")
check(not any(x.startswith("checkpoints/") for x in left), "3. the first run's checkpoints stayed")
print(f"3. a run in its own folder: {len(first)} files of the first run, {len(second)} of the "
      "second, the notes and plots untouched")

# A user's files named like temporaries (X.tmp beside cello's X) are
# theirs: a run and a restart in the folder leave them (cello's own
# temporaries are X.cello-tmp).
kept = os.path.join(root, "user-temporaries")
run_ok("3. set-up", [DEMO, *SHORT, "--output", kept, "--set", "Output/Checkpoint interval=5e-5",
                     "--set", "Output/Checkpoints kept=10"])
for name in ("summary.json.tmp", "statistics.csv.tmp", "vtk/cells_00001.vtp.tmp",
             "checkpoints/checkpoint_000000000050.h5.tmp"):
    open(os.path.join(kept, name), "w").write("a user's")
run_ok("3. a rerun beside them", [DEMO, *SHORT, "--output", kept, "--set",
                                  "Output/Checkpoint interval=5e-5", "--set",
                                  "Output/Checkpoints kept=10"])
run_ok("3. a restart beside them",
       ["--restart", os.path.join(kept, "checkpoints", "checkpoint_000000000100.h5")])
for name in ("summary.json.tmp", "statistics.csv.tmp", "vtk/cells_00001.vtp.tmp",
             "checkpoints/checkpoint_000000000050.h5.tmp"):
    path = os.path.join(kept, name)
    check(os.path.exists(path) and open(path).read() == "a user's",
          f"3. a run or a restart removed or changed the user's {name}")
print("3. a user's X.tmp files stay through a run and a restart")

# 4. A tampered manifest; links.
tampered = os.path.join(root, "tampered")
run_ok("4. set-up", [DEMO, *SHORT, "--output", tampered])
victim = os.path.join(root, "victim.txt")
open(victim, "w").write("outside")
with open(os.path.join(tampered, MANIFEST), "a") as m:
    m.write("file ../victim.txt\n")
refused("4. a manifest naming a path outside its folder", [DEMO, *SHORT, "--output", tampered],
        "'../victim.txt' is not a path inside the folder", [tampered, victim])
linked = os.path.join(root, "linked")
run_ok("4. set-up", [DEMO, *SHORT, "--output", linked])
elsewhere = os.path.join(root, "elsewhere")
os.makedirs(elsewhere)
open(os.path.join(elsewhere, "cells_00000.vtp"), "w").write("not in the folder")
shutil.rmtree(os.path.join(linked, "vtk"))
os.symlink(elsewhere, os.path.join(linked, "vtk"))
refused("4. vtk/ a link to another folder", [DEMO, *SHORT, "--output", linked],
        "holds 'vtk', where a run writes", [linked, elsewhere])
workdir = os.path.join(root, "workdir")
os.makedirs(os.path.join(workdir, "output"))
os.symlink(elsewhere, os.path.join(workdir, "output", "demo"))
refused("4. output/<Scene/Name> a link out of output/", ["--check", DEMO], "outside output/",
        [workdir, elsewhere], cwd=workdir)

blocked = os.path.join(root, "manifest-a-folder")
os.makedirs(os.path.join(blocked, MANIFEST))
refused("4. a folder where the manifest goes", [DEMO, *SHORT, "--output", blocked],
        "holds 'cello-manifest.txt', where a run writes", [blocked])
dangling = os.path.join(root, "dangling")
os.symlink(os.path.join(root, "nowhere"), dangling)
refused("4. a dangling link as the output folder", [DEMO, *SHORT, "--output", dangling],
        "which does not exist", [root])

# 5. A scene file the run would replace.
inside = os.path.join(root, "inside")
run_ok("5. set-up", [DEMO, *SHORT, "--output", inside])
refused("5. a run's own parameters.prm as its scene",
        [os.path.join(inside, "parameters.prm"), "--output", inside],
        "is the run's own 'parameters.prm'", [inside])

# 6. Restarts.
project = os.path.join(root, "project")
os.makedirs(os.path.join(project, "prms"))
os.makedirs(os.path.join(project, "meshes"))
shutil.copy(os.path.join(args.prms, "compression-cell1.prm"), os.path.join(project, "prms"))
for name in ("cell66.off", "cell1.links"):
    shutil.copy(os.path.join(args.prms, "..", "meshes", name), os.path.join(project, "meshes"))
scene = os.path.join(project, "prms", "compression-cell1.prm")
a = os.path.join(project, "runs", "a")
run_ok("6. run a", [scene, "--output", a, "--set", "Scene/End time=0.02", "--set",
                    "Output/Checkpoint interval=0.005", "--set", "Output/Checkpoints kept=10"])
checkpoint = os.path.join(a, "checkpoints", sorted(os.listdir(os.path.join(a, "checkpoints")))[1])
other = os.path.join(root, "other-run")
run_ok("6. another scene's run", [DEMO, *SHORT, "--output", other])
refused("6. a restart into another run's folder", ["--restart", checkpoint, "--output", other],
        "not the checkpoint's run", [a, other])
refused("6. a restart with End time before the checkpoint",
        ["--restart", checkpoint, "--set", "Scene/End time=0.001"],
        "lies before the checkpoint's t = 0.01 s", [a])
refused("6. a restart with --max-steps before the checkpoint",
        ["--restart", checkpoint, "--max-steps", "3"], "lies before the checkpoint's step", [a])
gone = os.path.join(root, "statistics-gone")
shutil.copytree(a, gone)
os.remove(os.path.join(gone, "statistics.csv"))
refused("6. a restart whose run lost its statistics.csv",
        ["--restart", os.path.join(gone, "checkpoints", os.path.basename(checkpoint))],
        "has no statistics.csv to continue", [gone])
loose = os.path.join(root, "loose.h5")
shutil.copy(checkpoint, loose)
refused("6. a checkpoint outside a run folder", ["--restart", loose],
        "not in a run folder's checkpoints/", [a])
mesh = os.path.join(project, "meshes", "cell66.off")
original = open(mesh).read()
lines = original.splitlines()
vertex = next(k for k, line in enumerate(lines) if len(line.split()) == 3 and "." in line)
x = lines[vertex].split()
lines[vertex] = " ".join([repr(float(x[0]) * 1.001), *x[1:]])
open(mesh, "w").write("\n".join(lines) + "\n")
refused("6. a restart after the mesh was edited", ["--restart", checkpoint],
        "is not what the checkpoint's run read", [a])
open(mesh, "w").write(original)
# A copied run folder restarts in the copy; the original stays as it was.
copy = os.path.join(root, "copy-of-a")
shutil.copytree(a, copy)
before = tree(a)
run_ok("6. the copy restarted", ["--restart", os.path.join(copy, "checkpoints",
                                                          os.path.basename(checkpoint))])
check(tree(a) == before, "6. restarting a copied run folder changed the original")
check(open(os.path.join(copy, "statistics.csv")).read() ==
      open(os.path.join(a, "statistics.csv")).read(),
      "6. the copy's restart did not end with the original's statistics")
# The project moved (its scene, meshes and runs): the restart finds them.
moved = os.path.join(root, "moved-project")
shutil.move(project, moved)
run_ok("6. the moved project restarted",
       ["--restart", os.path.join(moved, "runs", "a", "checkpoints", os.path.basename(checkpoint))])
print("6. a copied run folder and a moved project restart in place")

testing.finish("folder_ownership")
