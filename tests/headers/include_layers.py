#!/usr/bin/env python3
"""The include graph between the folders of include/graindem/ has no cycle.

Usage: include_layers.py ROOT   (ROOT: the folder holding graindem/)

A header of folder A that includes one of folder B makes an edge A -> B.
Folders are layers only if the edges never lead back: the core (core/,
storage/) below the neighbour search and contact laws, those below the
walls and drives, all of them below io/ and the simulation. Prints the
edges, each with the includes that make it, and the cycles (strongly
connected sets of folders) with the includes inside them; exits 1 on a
cycle. The umbrella header graindem/graindem.hpp includes everything and is
left out.
"""
import collections
import os
import re
import sys

UMBRELLA = "graindem.hpp"


def folder_of(rel):
    return rel.split("/")[0] if "/" in rel else "."


def edges(root):
    base = os.path.join(root, "graindem")
    e = collections.defaultdict(list)
    for d, _, files in os.walk(base):
        for f in sorted(files):
            if not f.endswith(".hpp"):
                continue
            rel = os.path.relpath(os.path.join(d, f), base)
            if rel == UMBRELLA:
                continue
            with open(os.path.join(d, f), encoding="utf-8") as h:
                for m in re.finditer(r"#include <graindem/([^>]+)>", h.read()):
                    a, b = folder_of(rel), folder_of(m.group(1))
                    if a != b:
                        e[(a, b)].append(f"{rel} -> {m.group(1)}")
    return e


def cycles(e):
    g = collections.defaultdict(set)
    for a, b in e:
        g[a].add(b)
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g[v]):
            if w not in index:
                visit(w)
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

    for v in sorted(set(g) | {b for bs in g.values() for b in bs}):
        if v not in index:
            visit(v)
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "include"
    e = edges(root)
    for (a, b), why in sorted(e.items()):
        print(f"{a} -> {b}: {len(why)} include(s), e.g. {why[0]}")
    found = cycles(e)
    for comp in found:
        print("cycle: " + " <-> ".join(comp))
        for (a, b), why in sorted(e.items()):
            if a in comp and b in comp:
                for w in why:
                    print(f"  {w}")
    if found:
        print(f"{len(found)} cycle(s) between folders")
        return 1
    print(f"no cycle between the {len({x for ab in e for x in ab})} folders")
    return 0


if __name__ == "__main__":
    sys.exit(main())
