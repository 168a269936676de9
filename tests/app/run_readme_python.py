#!/usr/bin/env python3
"""Runs every Python example of the README as written (the code blocks after a
<!-- python-example --> marker), from the repository root, and fails if one raises.

usage: run_readme_python.py README.md
"""
import os
import re
import sys


def main():
    readme = os.path.abspath(sys.argv[1])
    text = open(readme).read()
    blocks = re.findall(r"<!-- python-example -->\s*```python\n(.*?)```", text, re.S)
    if not blocks:
        sys.exit(f"{readme}: no <!-- python-example --> block")
    os.chdir(os.path.dirname(readme))
    for i, code in enumerate(blocks, 1):
        print(f"--- README Python example {i} ---", flush=True)
        exec(compile(code, f"README.md example {i}", "exec"), {"__name__": "__main__"})
    print(f"run_readme_python: {len(blocks)} example(s) ran")


if __name__ == "__main__":
    main()
