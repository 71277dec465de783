#!/usr/bin/env python3
"""Recompute Sigma, Pi, T, Z from a LAMMPS dump, independently of LAMMPS.

Used once to verify the conventions of in.shear (sign of Sigma, gamma_n = 2
eta, dof of T, what contact/atom counts, Lees-Edwards velocity shift).
Brute force O(N^2); fine for N <= ~2000.

The dump must be a "custom" dump with columns  id type x y z vx vy vz radius
mass  (optionally c_cont) of a triclinic box sheared with
fix deform xy erate GAMMA remap v, e.g. add to in.shear before a run:

  dump d all custom 100 dump.* id type x y z vx vy vz radius mass c_cont
  dump_modify d format float %.17g

  check_dump.py dump.200 --gamma 1e-2 [--eta 1] [--lag-strain 0]

Notes
* At the first step of a run (setup) LAMMPS recomputes forces with the
  current box and full-step velocities: the recomputed values match the
  thermo output of that step to round-off.
* Mid-run, fix deform updates the box at the end of the step, i.e. after
  the forces were computed, so the forces of step n saw the tilt of step
  n-1.  Pass --lag-strain GAMMA*dt to reproduce the in-run contact count
  exactly (the stress then still differs slightly because LAMMPS evaluated
  the damping with half-step velocities).
"""
import argparse
import math


def read_dump(fn):
    lines = open(fn).read().split("\n")
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    j = [k for k, s in enumerate(lines) if s.startswith("ITEM: BOX BOUNDS")][0]
    box = [list(map(float, lines[j + 1 + k].split())) for k in range(3)]
    cols = lines[j + 4].split()[2:]
    rows = [list(map(float, lines[j + 5 + k].split())) for k in range(n)]
    return box, {c: i for i, c in enumerate(cols)}, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dump")
    ap.add_argument("--gamma", type=float, required=True)
    ap.add_argument("--eta", type=float, default=1.0)
    ap.add_argument("--lag-strain", type=float, default=0.0)
    a = ap.parse_args()

    b, c, rows = read_dump(a.dump)
    xy, xz, yz = b[0][2], b[1][2], b[2][2]
    xlo = b[0][0] - min(0, xy, xz, xy + xz)
    xhi = b[0][1] - max(0, xy, xz, xy + xz)
    ylo = b[1][0] - min(0, yz)
    yhi = b[1][1] - max(0, yz)
    zlo, zhi = b[2][0], b[2][1]
    lx, ly, lz = xhi - xlo, yhi - ylo, zhi - zlo
    xy -= a.lag_strain * ly
    vol = lx * ly * lz
    X = [(r[c["x"]], r[c["y"]], r[c["z"]]) for r in rows]
    V = [(r[c["vx"]], r[c["vy"]], r[c["vz"]]) for r in rows]
    R = [r[c["radius"]] for r in rows]
    M = [r[c["mass"]] for r in rows]
    N = len(rows)

    # kinetic part with peculiar velocity u = v - gamma*(y - ylo) xhat
    P = [[0.0] * 3 for _ in range(3)]
    T = 0.0
    for i in range(N):
        u = (V[i][0] - a.gamma * (X[i][1] - ylo), V[i][1], V[i][2])
        for p in range(3):
            for q in range(3):
                P[p][q] += M[i] * u[p] * u[q]
        T += M[i] * (u[0] ** 2 + u[1] ** 2 + u[2] ** 2)
    T /= 3 * N

    ncont = 0
    cnt = [0] * N
    for i in range(N):
        for j in range(i + 1, N):
            d = [X[i][k] - X[j][k] for k in range(3)]
            mz = round(d[2] / lz); d[2] -= mz * lz; d[1] -= mz * yz; d[0] -= mz * xz
            my = 0
            for _ in range(2):  # two passes for the skewed cell
                m1 = round(d[1] / ly); d[1] -= m1 * ly; d[0] -= m1 * xy; my += m1
                d[0] -= round(d[0] / lx) * lx
            rs = R[i] + R[j]
            r2 = d[0] ** 2 + d[1] ** 2 + d[2] ** 2
            if r2 >= rs * rs:
                continue
            r = math.sqrt(r2)
            nvec = [d[k] / r for k in range(3)]
            # image of j used here sits at x_j + my*(xy, ly, 0): velocity shifted
            # by my*gamma*ly in x (Lees-Edwards / remap v)
            vj = (V[j][0] + my * a.gamma * ly, V[j][1], V[j][2])
            vn = sum((V[i][k] - vj[k]) * nvec[k] for k in range(3))
            # F = k delta - eta v_n  (== Kn delta - m_eff gamma_n v_n, gamma_n = eta/m_eff)
            F = (rs - r) - a.eta * vn
            for p in range(3):
                for q in range(3):
                    P[p][q] += d[p] * F * nvec[q]
            ncont += 1
            cnt[i] += 1
            cnt[j] += 1
    P = [[P[p][q] / vol for q in range(3)] for p in range(3)]
    print("box L=%r %r %r tilt xy=%r (lag-corrected)" % (lx, ly, lz, xy))
    print("Sigma=-Pxy %r  Pi=Pyy %r  T %r  Z %r" % (-P[0][1], P[1][1], T, 2.0 * ncont / N))
    if "c_cont" in c:
        cc = [r[c["c_cont"]] for r in rows]
        bad = sum(1 for i in range(N) if cc[i] != cnt[i])
        print("Z from c_cont %r  (per-atom mismatches: %d)" % (sum(cc) / N, bad))


if __name__ == "__main__":
    main()
