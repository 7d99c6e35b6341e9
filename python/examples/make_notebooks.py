"""Writes each example script's notebook twin: the script's `# %%` cells
(`# %% [markdown]` cells as Markdown) as a Jupyter notebook of the same
name. python/tests/test_examples.py checks that the two agree.
usage: python make_notebooks.py   (in python/examples)"""

import json
import pathlib
import sys


def cells_of(script: str):
    """The script's cells: (kind, source) with kind "code" or "markdown"."""
    cells, kind, lines = [], None, []
    for line in script.splitlines():
        if line.startswith("# %%"):
            if kind is not None:
                cells.append((kind, "\n".join(lines).strip("\n")))
            kind, lines = ("markdown" if "[markdown]" in line else "code"), []
        elif kind == "markdown":
            lines.append(line[2:] if line.startswith("# ") else line.lstrip("#"))
        elif kind == "code":
            lines.append(line)
    if kind is not None:
        cells.append((kind, "\n".join(lines).strip("\n")))
    return cells


def notebook(script: str) -> dict:
    cells = []
    for index, (kind, source) in enumerate(cells_of(script)):
        cell = {
            "cell_type": kind,
            "id": f"cell-{index}",
            "metadata": {},
            "source": source.splitlines(keepends=True),
        }
        if kind == "code":
            cell.update(execution_count=None, outputs=[])
        cells.append(cell)
    return {
        "cells": cells,
        "metadata": {
            "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
            "language_info": {"name": "python"},
        },
        "nbformat": 4,
        "nbformat_minor": 5,
    }


if __name__ == "__main__":
    here = pathlib.Path(__file__).parent
    for script in sorted(here.glob("*.py")):
        if script.name == pathlib.Path(__file__).name:
            continue
        target = script.with_suffix(".ipynb")
        target.write_text(json.dumps(notebook(script.read_text()), indent=1) + "\n")
        print(f"wrote {target}", file=sys.stderr)
