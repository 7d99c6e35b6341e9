#!/usr/bin/env python3
"""Checks the module graph of every crate: no circle between the files of a
crate (a module `use`s or names another through `crate::`/`super::`, tests
excluded), none between its folders (every file of a folder counted as the
folder), and no module under crates/pancoat/src/commands/ uses another
command module. Prints each offence and exits 1, or exits 0."""
import os
import re
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def modules(src):
    found = {}
    for folder, _, files in os.walk(src):
        for name in files:
            if name.endswith(".rs"):
                path = os.path.join(folder, name)
                module = os.path.relpath(path, src)[:-3]
                if module.endswith("/mod"):
                    module = module[:-4]
                found[module.replace("/", "::")] = path
    return found


def without_tests_and_comments(text):
    cut = text.find("#[cfg(test)]")
    text = text if cut < 0 else text[:cut]
    return re.sub(r"//.*", "", text)


def graph(src):
    mods = modules(src)
    edges = {m: set() for m in mods}
    for module, path in mods.items():
        text = without_tests_and_comments(open(path, encoding="utf-8").read())
        parent = module.rsplit("::", 1)[0] if "::" in module else ""
        refs = [h.group(1).split("::") for h in re.finditer(r"crate::([a-z_]+(?:::[a-z_]+)*)", text)]
        refs += [
            (parent.split("::") if parent else []) + h.group(1).split("::")
            for h in re.finditer(r"super::([a-z_]+(?:::[a-z_]+)*)", text)
        ]
        for group in re.finditer(r"use crate::\{([^}]*)\}", text):
            refs += [[part.strip().split("::")[0]] for part in group.group(1).split(",")]
        for path_parts in refs:
            for k in range(len(path_parts), 0, -1):
                target = "::".join(path_parts[:k])
                if target in mods and target != module and not module.startswith(target + "::"):
                    edges[module].add(target)
                    break
    return edges


def circles(edges):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in edges:
        if v not in index:
            visit(v)
    return out


def folder_circles(edges):
    """Circles between whole folders: each module counted as the top-level
    module (folder) it lies in, so that `report/mod.rs -> study` and
    `study/run.rs -> report` make a circle though no two files do."""

    def top(module):
        return module.split("::")[0]

    folders = {top(m): set() for m in edges}
    for module, targets in edges.items():
        for target in targets:
            if top(target) != top(module):
                folders[top(module)].add(top(target))
    return [c for c in circles(folders) if len(c) > 1]


failed = False
crates = os.path.join(root, "crates")
for crate in sorted(os.listdir(crates)):
    src = os.path.join(crates, crate, "src")
    if not os.path.isdir(src):
        continue
    edges = graph(src)
    for component in circles(edges):
        failed = True
        print(f"crates/{crate}: the modules {', '.join(component)} use each other in a circle")
    for component in folder_circles(edges):
        failed = True
        print(
            f"crates/{crate}: the folders {', '.join(component)} use each other in a circle "
            "(through files inside them, e.g. a folder's mod.rs and a file of another folder)"
        )
    if crate == "pancoat":
        for module, targets in edges.items():
            if module.startswith("commands::"):
                for target in targets:
                    if target.startswith("commands::") or target == "commands":
                        failed = True
                        print(f"crates/pancoat: {module} uses the command module {target}")
sys.exit(1 if failed else 0)
