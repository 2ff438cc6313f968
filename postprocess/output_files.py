"""Writing postprocessing results the way cello writes its own: under a
temporary name, renamed into place, so that no half file is ever left."""
import json
import os


def write_text(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n")


def save_figure(fig, path, dpi=120):
    # matplotlib picks the format from the extension: keep .png last.
    fig.savefig(path + ".tmp.png", dpi=dpi)
    os.replace(path + ".tmp.png", path)
