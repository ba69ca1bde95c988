#!/usr/bin/python3
"""Independent reference for the yielding pier (docs/validation.md, "The yielding pier").

The textbook elastoplastic SDOF: T = 0.5 s, 5 % damping, under the 1559-point El Centro
record, normalised strengths f_y / f_o = 0.5, 0.25, 0.125 (f_o the elastic system's peak
force). Solved here without any of bridgepound's code: Newmark's average acceleration with
Newton iterations and an elastic-perfectly-plastic return map, at the record's dt / 20 with
the record interpolated linearly between its samples.

    /usr/bin/python3 tools/reference/epp_sdof.py [RECORD.at2]

Prints u_o and f_o / w, then per strength u_m, the ductility u_m / u_y and the permanent
deformation u - f_s / k at the end. Takes about 4 s (numpy).
"""
import re
import sys

import numpy as np

G = 9.80665


def read_at2(path):
    lines = open(path).read().splitlines()
    npts = int(re.search(r"NPTS\s*=\s*(\d+)", lines[3], re.I).group(1))
    dt = float(re.search(r"DT\s*=\s*([\d.Ee+-]+)", lines[3], re.I).group(1))
    a = np.array(" ".join(lines[4:]).split(), float)[:npts]
    return a * G, dt


def run(ag, dt, fy, sub, period=0.5, zeta=0.05, m=1.0):
    """Peak |u| and permanent deformation of the EPP oscillator (fy = inf: elastic)."""
    w = 2 * np.pi / period
    k, c = m * w * w, 2 * zeta * m * w
    h = dt / sub
    t = np.arange(len(ag) * sub) * h
    p = -m * np.interp(t, np.arange(len(ag)) * dt, ag)
    u = v = fs = 0.0
    acc = (p[0] - c * v - fs) / m
    umax = 0.0
    for n in range(len(t) - 1):
        u1 = u
        for _ in range(30):  # Newton on u(t + h), the spring's force by the return map
            f1, kt = fs + k * (u1 - u), k
            if abs(f1) > fy:
                f1, kt = np.sign(f1) * fy, 0.0
            a1 = 4 / h**2 * (u1 - u) - 4 / h * v - acc
            v1 = v + h / 2 * (acc + a1)
            r = p[n + 1] - m * a1 - c * v1 - f1
            if abs(r) < 1e-13:
                break
            u1 += r / (4 * m / h**2 + 2 * c / h + kt)
        fs = fs + k * (u1 - u)
        if abs(fs) > fy:
            fs = np.sign(fs) * fy
        a1 = 4 / h**2 * (u1 - u) - 4 / h * v - acc
        v, acc, u = v + h / 2 * (acc + a1), a1, u1
        umax = max(umax, abs(u))
    return umax, u - fs / k


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/ground-motions/elcentro-1940-ns-1559pts-dt002.at2"
    ag, dt = read_at2(path)
    k = (2 * np.pi / 0.5) ** 2
    uo, _ = run(ag, dt, np.inf, 20)
    fo = k * uo
    print("u_o %.7f m = %.6f in, f_o/w = %.6f" % (uo, uo / 0.0254, fo / G))
    for f in (0.5, 0.25, 0.125):
        um, up = run(ag, dt, f * fo, 20)
        print("f_y/f_o %g: u_m %.7f m = %.6f in, ductility %.6f, u_p %.7f m" % (f, um, um / 0.0254, um / (f * fo / k), up))


if __name__ == "__main__":
    main()
