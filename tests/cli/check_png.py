#!/usr/bin/python3
# The figures the postprocess scripts draw from the output of
# check_output_contract.py's runs (its fixtures).
# labels: scene
# ctest: postprocess.plot_statistics @BINARY@/contract-output/demo/statistics.png --
#   @PY@ @SOURCE@/postprocess/plot_statistics.py @BINARY@/contract-output/demo
# fixtures required: demo_output
# The Fig. 5 and time-series figures of the default scene of scripts/run:
# both run the script that writes both figures into one directory.
# ctest: postprocess.aggregation_figures.fig5_top_views
#   @BINARY@/contract-output/aggregation-diffusion/fig5_top_views.png --
#   @PY@ @SOURCE@/postprocess/aggregation_figures.py @BINARY@/contract-output/aggregation-diffusion
# fixtures required: aggregation_output
# resource lock: aggregation_figures
# ctest: postprocess.aggregation_figures.aggregation_series
#   @BINARY@/contract-output/aggregation-diffusion/aggregation_series.png --
#   @PY@ @SOURCE@/postprocess/aggregation_figures.py @BINARY@/contract-output/aggregation-diffusion
# fixtures required: aggregation_output
# resource lock: aggregation_figures
"""Runs a plotting command and checks that it wrote a non-trivial PNG.

usage: check_png.py FILE.png -- CMD...
"""
import os
import subprocess
import sys

png, command = sys.argv[1], sys.argv[3:]
if os.path.exists(png):
    os.remove(png)
result = subprocess.run(command, capture_output=True, text=True)
if result.returncode != 0:
    sys.exit(f"plot command failed ({result.returncode}): {result.stderr}")
with open(png, "rb") as f:
    data = f.read()
if not data.startswith(b"\x89PNG\r\n\x1a\n") or len(data) < 5000:
    sys.exit(f"{png} is not a plausible PNG ({len(data)} bytes)")
print(f"ok: {png}, {len(data)} bytes")
