"""Running cello scenes from the sorting studies: one run with --set
overrides, read back as its summary and statistics rows, and many runs at
once on a few worker threads (each run is its own process)."""
import concurrent.futures
import csv
import json
import os
import statistics
import subprocess


def default_cello():
    """$CELLO, or build/cello of this checkout."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.environ.get("CELLO") or os.path.join(here, "..", "build", "cello")


def run_scene(cello, prm, output, sets, vtk=False):
    """Runs @p prm with the overrides @p sets into @p output; returns
    (summary, statistics rows as dicts of floats). Raises RuntimeError
    with cello's message when the run fails."""
    command = [cello, prm, "--quiet", "--output", output,
               "--set", f"Output/VTK={'true' if vtk else 'false'}",
               "--set", "Output/Postprocess="]
    for s in sets:
        command += ["--set", s]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)}:\n{result.stderr.strip()}")
    summary = json.load(open(os.path.join(output, "summary.json")))
    rows = [{k: float(v) for k, v in row.items()}
            for row in csv.DictReader(open(os.path.join(output, "statistics.csv")))]
    return summary, rows


def run_all(jobs, workers=2):
    """@p jobs: [(key, callable)]; returns {key: result} (callables run on
    @p workers threads)."""
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        futures = {key: pool.submit(job) for key, job in jobs}
        return {key: f.result() for key, f in futures.items()}


def first_time_above(rows, column, threshold):
    """The first output time at which @p column reaches @p threshold, or
    None."""
    for row in rows:
        if row[column] >= threshold:
            return row["time"]
    return None


def median(values):
    return statistics.median(values) if values else float("nan")
