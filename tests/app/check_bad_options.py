#!/usr/bin/env python3
"""Options out of their range are refused with a clear message and exit 2, never replaced
silently (a speed of 0 once fell back to the reference speed, a negative length wrote an
unconverted copy, NaN rudder angles were accepted), and so are implausible but finite values in a
coefficient set.

usage: check_bad_options.py MANTA SET.json WORK_DIR
"""
import json
import os
import subprocess
import sys


def main():
    manta, set_file, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    os.makedirs(work, exist_ok=True)
    cases = [
        (["turn", set_file, "--speed", "0"], "--speed: must be positive"),
        (["turn", set_file, "--speed", "-1"], "--speed: must be positive"),
        (["turn", set_file, "--speed", "1e999"], "is not a finite number"),
        (["convert", set_file, "--length", "-4.356", "--out", os.path.join(work, "x.json")], "--length: must be positive"),
        (["pullout", set_file, "--turn-time", "0"], "--turn-time: must be positive"),
        (["zigzag", set_file, "--switch", "1000"], "--switch"),
        (["report", set_file, "--out", os.path.join(work, "r"), "--rudders", "nan"], "not a finite number"),
        (["stability", os.path.dirname(set_file)], "directory"),
        (["run", set_file.replace("vehicles/suboff_roddy1990.json", "geometry/suboff_aff8.toml"), "--panels",
          "2000000000"], "--panels"),
    ]
    base = json.load(open(set_file))
    for key, path, value in [("reference.length", ("reference", "length"), 1e-300),
                             ("coefficients.Zw", ("coefficients", "Zw", "value"), 1e308),
                             ("mass_properties.mass", ("mass_properties", "mass"), 1e-300),
                             ("mass_properties.weight", ("mass_properties", "weight"), 1.0),
                             ("mass_properties.buoyancy", ("mass_properties", "buoyancy"), 1e308)]:
        s = json.loads(json.dumps(base))
        d = s
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value
        f = os.path.join(work, key.replace(".", "_") + ".json")
        json.dump(s, open(f, "w"))
        cases.append((["stability", f], f + ": " + key))
    for args, message in cases:
        r = subprocess.run([manta] + args, capture_output=True, text=True)
        if r.returncode != 2 or message not in r.stderr:
            sys.exit(f"manta {' '.join(args)}: expected exit 2 and {message!r}; got {r.returncode}: {r.stderr[-300:]}")
    print(f"check_bad_options: {len(cases)} bad options and values refused with exit 2")


if __name__ == "__main__":
    main()
