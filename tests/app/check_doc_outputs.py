#!/usr/bin/env python3
"""Every snippet of program output in the README and docs/ is what the program prints today.

A snippet is a fenced code block preceded by a marker line

    <!-- output: manta ARGS... -->

(paths relative to the repository root; `manta` is the built CLI). The command is run from the
repository root and every non-empty line of the block must be one of its output lines (stdout and
stderr, whitespace runs compared as one space): a block may show a selection of the lines, never a
line the program does not print. Each file must hold at least one checked block if it names itself
in CHECKED below, so a marker cannot silently disappear.

    check_doc_outputs.py MANTA ROOT
"""
import glob
import os
import re
import shlex
import subprocess
import sys

CHECKED = ["README.md"]  # files that must keep at least one checked snippet
MARKER = re.compile(r"^<!--\s*output:\s*(.+?)\s*-->\s*$")


def normal(line):
    return " ".join(line.split())


def snippets(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if m:
            j = i + 1
            if j >= len(lines) or not lines[j].startswith("```"):
                raise SystemExit(f"{path}:{i + 1}: output marker not followed by a code block")
            k = j + 1
            while k < len(lines) and not lines[k].startswith("```"):
                k += 1
            yield i + 1, m.group(1), [l for l in lines[j + 1:k] if l.strip()]
            i = k
        i += 1


def main():
    manta, root = sys.argv[1], sys.argv[2]
    files = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    failures, checked = [], {}
    for path in files:
        rel = os.path.relpath(path, root)
        for line, command, block in snippets(path):
            args = shlex.split(command)
            if args[0] != "manta":
                raise SystemExit(f"{rel}:{line}: only manta commands can be checked")
            run = subprocess.run([manta] + args[1:], cwd=root, capture_output=True, text=True)
            if run.returncode != 0:
                failures.append(f"{rel}:{line}: `{command}` exited {run.returncode}: {run.stderr.strip()}")
                continue
            printed = {normal(l) for l in (run.stdout + run.stderr).splitlines()}
            for n, text in enumerate(block):
                if normal(text) not in printed:
                    failures.append(f"{rel}:{line + 2 + n}: not printed by `{command}`:\n    {text.strip()}")
            checked[rel] = checked.get(rel, 0) + 1
            print(f"{rel}:{line}: {len(block)} lines of `{command}` checked")
    for rel in CHECKED:
        if not checked.get(rel):
            failures.append(f"{rel}: no checked output snippet (marker <!-- output: manta ... -->)")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
