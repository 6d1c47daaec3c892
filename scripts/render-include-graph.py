#!/usr/bin/env python3
"""The include graph of raytracer/src/render: its files, its folders and the
folder -> folder arrows drawn from the `#include "render/..."` lines.

    scripts/render-include-graph.py            the work tree
    scripts/render-include-graph.py REV        a commit (read with git, no checkout)

A file directly in render/ belongs to the folder "render"; an arrow A -> B
(n) means n include lines in A's files name a header of B. Includes inside a
folder are counted, not drawn. docs/architecture.md shows the output for the
commit before render/ got its rooms and for main.
"""
import collections
import os
import re
import subprocess
import sys

ROOT = "raytracer/src/render"
INCLUDE = re.compile(r'^\s*#\s*include\s*"render/([^"]+)"')
SOURCE = (".h", ".cpp", ".inl")


def folder_of(path):  # path relative to ROOT
    head, _, _ = path.rpartition("/")
    return head.split("/")[0] if head else "render"


def files_at(repo, rev):
    """{relative path: text} of ROOT's sources in the work tree or at rev."""
    out = {}
    if rev is None:
        base = os.path.join(repo, ROOT)
        for d, _, names in os.walk(base):
            for n in names:
                if n.endswith(SOURCE):
                    p = os.path.join(d, n)
                    with open(p, encoding="utf-8") as f:
                        out[os.path.relpath(p, base)] = f.read()
        return out
    git = ["git", "-C", repo]
    names = subprocess.run(git + ["ls-tree", "-r", "--name-only", rev, ROOT + "/"], check=True,
                           capture_output=True, text=True).stdout.split()
    for p in names:
        if p.endswith(SOURCE):
            text = subprocess.run(git + ["show", rev + ":" + p], check=True, capture_output=True,
                                  text=True).stdout
            out[p[len(ROOT) + 1:]] = text
    return out


def main():
    repo = subprocess.run(["git", "rev-parse", "--show-toplevel"], check=True, capture_output=True,
                          text=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    rev = sys.argv[1] if len(sys.argv) > 1 else None
    files = files_at(repo, rev)
    if not files:
        sys.exit(f"render-include-graph: no sources under {ROOT} at {rev or 'the work tree'}")

    per_folder = collections.Counter(folder_of(p) for p in files)
    arrows, inside, unknown = collections.Counter(), collections.Counter(), []
    for path, text in sorted(files.items()):
        a = folder_of(path)
        for line in text.splitlines():
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if target not in files:
                unknown.append(f"{path}: render/{target}")
                continue
            b = folder_of(target)
            (inside if a == b else arrows)[(a, b) if a != b else a] += 1

    print(f"render/ include graph at {rev or 'the work tree'}")
    print(f"files: {len(files)}   folders: {len(per_folder)}   arrows: {len(arrows)}")
    for f in sorted(per_folder):
        print(f"  {f + '/':<13} {per_folder[f]:3d} files, {inside[f]:3d} includes inside")
    for (a, b), n in sorted(arrows.items()):
        back = " (both ways)" if (b, a) in arrows else ""
        print(f"  {a} -> {b} ({n}){back}")
    for u in unknown:
        print(f"  unresolved: {u}")


if __name__ == "__main__":
    main()
