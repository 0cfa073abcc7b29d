#!/usr/bin/env python3
"""The build's layer links say what the includes do (docs/architecture.md, "Layers").

For every library crossray_<layer> built from src/<layer>/ (the crossray command, from src/cli/,
and the run-time modules, crossray_module(NAME DIR) from src/DIR/), compares the layers its sources include ('#include "<layer>/...') with the
crossray_* libraries src/CMakeLists.txt links it to:
  - no phantom link: every crossray_* library a layer links, it includes;
  - nothing used unlinked: every layer a layer includes is reachable through its links;
  - the links form no cycle.
A module the command opens at run time counts as linked where CMake adds it as a dependency
(add_dependencies(TARGET MODULE)): the target reaches the module's code through it. Such a
run-time link needs no include (a lower layer may open a module that implements its interface:
the OIIO module serves input and image through the command).
Prints each violation and exits 1; exits 0 when the graph is clean.
usage: check_layers.py SOURCE_DIR"""
import os
import re
import sys

src = os.path.join(sys.argv[1], "src")
cmake = open(os.path.join(src, "CMakeLists.txt"), encoding="utf-8").read()
# Libraries that are not layers of their own folder.
NOT_LAYERS = {"crossray_options", "crossray_version"}

layers = {}  # target -> folder
for m in re.finditer(r"crossray_library\((crossray_\w+)\s+(\w+)\)", cmake):
    layers[m.group(1)] = m.group(2)
for m in re.finditer(r"crossray_module\((crossray_\w+)\s+(\w+)\)", cmake):
    layers[m.group(1)] = m.group(2)
layers["crossray"] = "cli"
folder_target = {folder: target for target, folder in layers.items()}

links = {target: set() for target in layers}
for m in re.finditer(r"target_link_libraries\((crossray\w*)\s([^)]*)\)", cmake):
    if m.group(1) in links:
        links[m.group(1)] |= {t for t in re.findall(r"\bcrossray_\w+", m.group(2))
                              if t not in NOT_LAYERS}

runtime = {target: set() for target in layers}
for m in re.finditer(r"add_dependencies\((crossray\w*)\s([^)]*)\)", cmake):
    if m.group(1) in runtime:
        runtime[m.group(1)] |= {t for t in re.findall(r"\bcrossray_\w+", m.group(2)) if t in layers}

include = re.compile(r'^\s*#\s*include\s+"(\w+)/', re.M)
includes = {}
for target, folder in layers.items():
    used = set()
    for root, _, files in os.walk(os.path.join(src, folder)):
        for name in files:
            if name.endswith((".cpp", ".hpp", ".glsl")):
                text = open(os.path.join(root, name), encoding="utf-8").read()
                used |= {folder_target[f] for f in include.findall(text)
                         if f in folder_target and f != folder}
    includes[target] = used


def reachable(target):
    seen, todo = set(), list(links[target] | runtime[target])
    while todo:
        t = todo.pop()
        if t not in seen:
            seen.add(t)
            todo.extend(links.get(t, ()) | runtime.get(t, set()))
    return seen


problems = []
for target in sorted(layers):
    for phantom in sorted(links[target] - includes[target]):
        problems.append(f"{target} links {phantom} but src/{layers[target]}/ includes nothing "
                        f"of src/{layers.get(phantom, '?')}/")
    for missing in sorted(includes[target] - reachable(target)):
        problems.append(f"src/{layers[target]}/ includes src/{layers[missing]}/ but {target} "
                        f"does not link {missing}")
    if target in reachable(target):
        problems.append(f"{target} depends on itself through its links (a cycle)")
for p in problems:
    print("check_layers:", p)
print(f"check_layers: {len(layers)} layers, {sum(map(len, links.values()))} links, "
      f"{sum(map(len, runtime.values()))} run-time links, "
      f"{len(problems)} problem(s)")
sys.exit(1 if problems else 0)
