"""Writing postprocessing results the way cello writes its own: under a
temporary name, renamed into place, so that no half file is ever left. The
temporary name is this process's own, so that two processes writing the
same result (two tests running one script on one output) never rename
each other's file."""
import json
import os


def _temporary(path, suffix=""):
    return f"{path}.{os.getpid()}.tmp{suffix}"


def write_text(path, text):
    temporary = _temporary(path)
    with open(temporary, "w") as f:
        f.write(text)
    os.replace(temporary, path)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n")


def save_figure(fig, path, dpi=120):
    # matplotlib picks the format from the extension: keep .png last.
    temporary = _temporary(path, ".png")
    fig.savefig(temporary, dpi=dpi)
    os.replace(temporary, path)
