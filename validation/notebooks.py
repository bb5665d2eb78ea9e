"""Executes every notebook of docs/notebooks/ in a fresh kernel, from its own folder, and fails
on the first cell that raises (each notebook checks what it shows). The committed notebooks carry
no outputs; `--write` keeps the executed ones in target/notebooks/.

    python validation/notebooks.py [--write]
"""

import argparse
import glob
import os
import sys
import time

import nbclient
import nbformat

HERE = os.path.dirname(os.path.abspath(__file__))
FOLDER = os.path.join(HERE, "..", "docs", "notebooks")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="write the executed notebooks to target/notebooks/")
    args = parser.parse_args()
    paths = sorted(glob.glob(os.path.join(FOLDER, "*.ipynb")))
    if not paths:
        sys.exit(f"no notebook in {FOLDER}")
    for path in paths:
        start = time.monotonic()
        notebook = nbformat.read(path, as_version=4)
        client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                         resources={"metadata": {"path": FOLDER}})
        try:
            client.execute()
        except nbclient.exceptions.CellExecutionError as e:
            sys.exit(f"{os.path.relpath(path)}: {e}")
        print(f"{os.path.relpath(path)}: {len(notebook.cells)} cells in {time.monotonic() - start:.1f} s")
        if args.write:
            out = os.path.join(HERE, "..", "target", "notebooks")
            os.makedirs(out, exist_ok=True)
            nbformat.write(notebook, os.path.join(out, os.path.basename(path)))


if __name__ == "__main__":
    main()
