#!/usr/bin/env python3
"""Calling overhead of the Python API: the same loop of N turning circles (shipped SUBOFF set,
20° rudder, 3.3439 m/s, 600 s) in C++ (build/bench/manta_turn_loop: the library call and its
JSON metrics) and through manta in Python (which also returns each run's time series as numpy
arrays and its metrics as a dict). Prints both times and the overhead; the target is at most 10 %.

The loops run in blocks, alternately, each block in a fresh process: a single process's speed
on this machine depends on where its memory lands (the same C++ loop runs at 11.7 or 15.9 ms per
turn from one process to the next), so one process per side would compare two draws of that.

usage: /usr/bin/python3 bench/python_overhead.py [N=1000] [BUILD=build] [BLOCKS=20]
"""
import os
import subprocess
import sys
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
set_file = os.path.join(root, "data", "vehicles", "suboff_roddy1990.json")


def python_block(build, k):
    sys.path.insert(0, os.path.join(build, "python"))
    import manta
    model = manta.VehicleModel(manta.read_set(set_file))
    total = 0.0
    t0 = time.perf_counter()
    for _ in range(k):
        r = manta.turning_circle(model, 20, speed=3.3439)
        total += r["metrics"]["tactical_diameter_m"]
    dt = time.perf_counter() - t0
    print(f"{dt} {total / k} {r['time_series']['t'].size}")


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--block":
        return python_block(sys.argv[2], int(sys.argv[3]))
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    build = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "build"))
    blocks = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    k = n // blocks
    cxx = py = 0.0
    cxx_blocks, py_blocks = [], []
    for _ in range(blocks):
        line = subprocess.run([os.path.join(build, "bench", "manta_turn_loop"), set_file, str(k)], check=True,
                              capture_output=True, text=True).stdout
        cxx_blocks.append(float(line.split(" in ")[1].split(" s")[0]))
        out = subprocess.run([sys.executable, __file__, "--block", build, str(k)], check=True, capture_output=True,
                             text=True).stdout.split()
        py_blocks.append(float(out[0]))
        diameter, samples = float(out[1]), int(out[2])
    cxx, py, n = sum(cxx_blocks), sum(py_blocks), k * blocks
    print(f"C++:    {n} turning circles in {cxx:.3f} s ({1e3 * cxx / n:.3f} ms each; blocks of {k}: "
          f"{1e3 * min(cxx_blocks) / k:.2f}-{1e3 * max(cxx_blocks) / k:.2f} ms)")
    print(f"Python: {n} turning circles in {py:.3f} s ({1e3 * py / n:.3f} ms each; blocks of {k}: "
          f"{1e3 * min(py_blocks) / k:.2f}-{1e3 * max(py_blocks) / k:.2f} ms); tactical diameter {diameter:.4f} m, "
          f"{samples} samples per run as numpy arrays")
    print(f"overhead of the Python call: {100 * (py - cxx) / cxx:+.1f} % (target <= 10 %)")


if __name__ == "__main__":
    main()
