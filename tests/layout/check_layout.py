#!/usr/bin/env python3
"""check_layout.py — the source tree's shape, as issue 12 asks for it.

1. No two source files call or include each other, directly or around a loop.
   Calls come from the object files the build made (nm: what each defines and
   what it needs), includes from the sources' #include "..." lines; the nodes
   are files (a .c file calling another, a file including a header).
2. Libraries are layered: core knows no stage; sim/model knows neither
   sim/modal nor sim/doe; the pipeline links no stage library; no stage
   library includes a header of a stage above it.
3. No function longer than MAX_LINES lines (opening line to closing brace)
   unless the line before it carries "one formula" in a comment.

Usage: check_layout.py SOURCE_DIR BUILD_DIR. Prints one line per finding and
exits 1 when there is any (0 when the tree is clean)."""
import os
import re
import subprocess
import sys

MAX_LINES = 120
CODE_DIRS = ["core", "ingest", "reconstruct", "spectral", "sim", "validate", "pipeline",
             "calibrate", "fixtures"]
# Library layers, lowest first: a folder may use only folders of a lower rank
# (same rank: only itself). fixtures (the test day's generators) sits beside
# the model, below validate; pipeline and calibrate are above the stages.
RANK = {"core": 0, "ingest": 1, "spectral": 1, "reconstruct": 2, "sim/model": 2,
        "sim/modal": 3, "sim/doe": 3, "fixtures": 3, "validate": 3, "calibrate": 4,
        "pipeline": 5}


def module_of(path):
    """The graph's node of a file: the file itself."""
    return path


def folder_of(path):
    for key in sorted(RANK, key=len, reverse=True):
        if path == key or path.startswith(key + "/"):
            return key
    return None


def sources(src):
    out = []
    for top in CODE_DIRS:
        for root, _, files in os.walk(os.path.join(src, top)):
            for f in files:
                if f.endswith((".c", ".h")):
                    out.append(os.path.relpath(os.path.join(root, f), src))
    return sorted(out)


def header_index(files):
    """'snowride/sim.h' and 'track.h' -> list of repo paths holding them."""
    idx = {}
    for f in files:
        if f.endswith(".h"):
            base = os.path.basename(f)
            if "/include/snowride/" in f:
                idx.setdefault("snowride/" + base, []).append(f)
            idx.setdefault(base, []).append(f)
    return idx


def include_edges(src, files, idx):
    edges = set()
    for f in files:
        here = os.path.dirname(f)
        with open(os.path.join(src, f), encoding="utf-8", errors="replace") as fh:
            for line in fh:
                m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                if not m:
                    continue
                name = m.group(1)
                local = os.path.normpath(os.path.join(here, name))
                if local in files:
                    target = local
                elif name in idx and len(idx[name]) == 1:
                    target = idx[name][0]
                else:
                    continue
                a, b = module_of(f), module_of(target)
                if a != b:
                    edges.add((a, b, "includes"))
    return edges


def call_edges(src, build):
    """File -> file edges from nm over every object file of the build (one nm
    call per batch of objects, -A naming the object on every line)."""
    objects = {}
    for root, _, files in os.walk(build):
        if "CMakeFiles" not in root:
            continue
        for f in files:
            if not f.endswith(".c.o"):
                continue
            # <build>/<dir>/CMakeFiles/<target>.dir/<relative source path>.o
            rel = root.split(".dir", 1)[-1].lstrip("/")
            tgt_dir = os.path.relpath(root.split("/CMakeFiles/")[0], build)
            cand = os.path.normpath(os.path.join(tgt_dir, rel, f[:-2]))
            if os.path.exists(os.path.join(src, cand)) and folder_of(cand):
                objects[os.path.join(root, f)] = cand
    defined, needed = {}, {}
    paths = sorted(objects)
    for k in range(0, len(paths), 200):
        batch = paths[k:k + 200]
        try:
            out = subprocess.run(["nm", "-A"] + batch, capture_output=True, text=True).stdout
        except OSError:
            continue
        for line in out.splitlines():
            obj, _, rest = line.partition(": ") if ": " in line else line.partition(":")
            mod = objects.get(obj)
            if not mod:
                continue
            parts = rest.split()
            if len(parts) == 3 and parts[1] in "TDRB":
                defined.setdefault(parts[2], set()).add(mod)
            elif len(parts) == 2 and parts[0] == "U":
                needed.setdefault(mod, set()).add(parts[1])
    edges = set()
    for mod, syms in needed.items():
        for s in syms:
            for owner in defined.get(s, ()):
                if owner != mod:
                    edges.add((mod, owner, "calls"))
    return edges


def cycles(edges):
    graph = {}
    for a, b, _ in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


def layering(edges):
    bad = []
    for a, b, how in sorted(edges):
        fa, fb = folder_of(a), folder_of(b)
        if not fa or not fb or fa == fb:
            continue
        if RANK[fb] >= RANK[fa]:
            bad.append(f"layering: {a} ({fa}) {how} {b} ({fb}), which is not below it")
    return bad


def long_functions(src, files):
    bad = []
    for f in files:
        if not f.endswith(".c"):
            continue
        with open(os.path.join(src, f), encoding="utf-8", errors="replace") as fh:
            lines = fh.readlines()
        i = 0
        while i < len(lines):
            line = lines[i]
            # a function definition starts at column 0 with a name and "(",
            # and its body's "{" is alone at column 0 (the project's style)
            if re.match(r"^[A-Za-z_][\w\s\*]*\b(\w+)\s*\(", line) and not line.rstrip().endswith(";"):
                j = i
                while j < len(lines) and not lines[j].startswith("{") and not lines[j].rstrip().endswith(";"):
                    j += 1
                if j < len(lines) and lines[j].startswith("{"):
                    k = j + 1
                    while k < len(lines) and not lines[k].startswith("}"):
                        k += 1
                    n = k - i + 1
                    name = re.match(r"^[A-Za-z_][\w\s\*]*\b(\w+)\s*\(", line).group(1)
                    prev = "".join(lines[max(0, i - 3):i])
                    if n > MAX_LINES and "one formula" not in prev:
                        bad.append(f"long function: {f}:{i + 1}: {name} has {n} lines (limit {MAX_LINES})")
                    i = k
            i += 1
    return bad


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    src, build = sys.argv[1], sys.argv[2]
    files = sources(src)
    edges = include_edges(src, set(files), header_index(files)) | call_edges(src, build)
    findings = []
    for comp in cycles(edges):
        findings.append("cycle: " + " -> ".join(comp) + " (these call or include each other)")
    findings += layering(edges)
    findings += long_functions(src, files)
    for f in findings:
        print(f)
    print(f"check_layout: {len(files)} files, {len(edges)} module edges, {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
