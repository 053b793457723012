#!/usr/bin/env python3
"""Two-way dependencies between the source files of src/.

Calls: the object files of BUILD/src, each using the symbols others define (nm), must
not form a circle (A uses B, B uses C, ..., which uses A).  Includes: the modules
(src/<layer>/rw_<m>.c with include/railwear/<m>.h or a private src/<layer>/rw_<m>.h)
must not include each other's headers in a circle, a source file including a header
being the edge.  Prints every circle (the strongly connected components of the graph)
and exits 1 when there is one.

Usage: tools/check-cycles.py BUILD_DIR
"""
import os
import re
import subprocess
import sys


def nm_symbols(obj):
    out = subprocess.run(["nm", obj], capture_output=True, text=True, check=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == "U":
            used.add(parts[1])
        elif len(parts) == 3 and parts[1] in "TDBRCW" and parts[1].isupper():
            defined.add(parts[2])
    return defined, used


def call_cycles(build):
    objs = []
    for root, _, files in os.walk(os.path.join(build, "src")):
        objs += [os.path.join(root, f) for f in files if f.endswith(".o")]
    syms = {o: nm_symbols(o) for o in sorted(objs)}
    owner = {}
    for o, (defined, _) in syms.items():
        for s in defined:
            owner[s] = o
    uses = {o: {owner[s] for s in used if s in owner and owner[s] != o} for o, (_, used) in syms.items()}
    return cycles(uses)


def cycles(graph):
    """Strongly connected components with more than one member (Tarjan), sorted."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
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

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def include_cycles(src_root="src"):
    """Module graph: module A -> B when a source file of A includes B's header (a
    module's private header, src/<layer>/rw_<m>_impl.h, is a module of its own: it
    has no source, so it depends on nothing)."""
    def key(path):
        base = os.path.splitext(os.path.basename(path))[0]
        return base[3:] if base.startswith("rw_") else base

    deps = {}
    for root, _, files in os.walk(src_root):
        for f in files:
            if not f.endswith(".c"):
                continue
            path = os.path.join(root, f)
            with open(path, encoding="utf-8") as fh:
                incs = INCLUDE.findall(fh.read())
            k = key(path)
            deps.setdefault(k, set()).update(key(i) for i in incs if key(i) != k)
    return cycles(deps)


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    # the detector itself: a circle of three and a chain must be told apart
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": {"c"}}) == []
    bad = 0
    for comp in call_cycles(sys.argv[1]):
        print("check-cycles: these files call each other in a circle: " + ", ".join(comp))
        bad = 1
    for comp in include_cycles():
        print("check-cycles: these modules include each other's headers in a circle: " + ", ".join(comp))
        bad = 1
    if not bad:
        print("check-cycles: no files of src/ depend on each other in a circle")
    return bad


if __name__ == "__main__":
    sys.exit(main())
