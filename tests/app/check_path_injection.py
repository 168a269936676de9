#!/usr/bin/env python3
"""Paths and names are never interpreted by a shell: a report folder named like a shell command
(and one with an apostrophe) is written as named and runs nothing; a vehicle name with a newline
or an appendage name with a dictionary directive is refused with FILE: KEY: reason, exit 2.

usage: check_path_injection.py MANTA SET.json WORK_DIR
"""
import os
import shutil
import subprocess
import sys


def main():
    manta, set_file, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in ("x'; touch pwned; echo '", "the team's report", "$(touch pwned2)"):
        r = subprocess.run([manta, "report", set_file, "--out", name, "--rudders", "20"], cwd=work,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"report --out {name!r} failed ({r.returncode}): {r.stderr[-600:]}")
        if not os.path.exists(os.path.join(work, name, "report.html")):
            sys.exit(f"report --out {name!r}: no report.html in the folder of that name")
    for pwned in ("pwned", "pwned2"):
        if os.path.exists(os.path.join(work, pwned)):
            sys.exit(f"a shell ran the command in a path: {pwned} exists")
    bad = {
        "name.toml": ('[vehicle]\nname = "boat\\ntouch pwned3"\n[hull]\ntype = "spheroid"\nlength = 5\ndiameter = 1\n',
                      "name.toml: vehicle.name: "),
        "part.toml": ('[hull]\ntype = "spheroid"\nlength = 5\ndiameter = 1\n[[appendage]]\n'
                      'name = "fin\\"; #include \\"/etc/passwd"\nroot_chord = 0.5\nspan = 0.3\nroot_leading_edge = 4\n',
                      "part.toml: appendage[0].name: "),
    }
    for file, (text, message) in bad.items():
        open(os.path.join(work, file), "w").write(text)
        r = subprocess.run([manta, "geometry", file], cwd=work, capture_output=True, text=True)
        if r.returncode != 2 or message not in r.stderr:
            sys.exit(f"{file}: expected exit 2 and {message!r}, got {r.returncode}: {r.stderr.strip()}")
    print("check_path_injection: paths passed as they are, hostile names refused")


if __name__ == "__main__":
    main()
