#!/usr/bin/python3
"""How much the zero-flux walls of a square substrate change the steady
field of a central disc source, on an annulus: the relative L2 distance
between the field of the box (the source and its wall images at
(2mL, 2nL), which is what cello's diffusion field converges to and
reports its error against) and the field of the same source on the
unbounded plane. Outside the source both are sums of A K0(r/ℓ); A
cancels in the ratio. K0 by its integral ∫ exp(−x cosh t) dt (numpy only).

usage: field_walls.py [--half-width 500] [--decay-length 100]
                      [--annulus 50 400] [--images 4]

Prints the distance (prms/field-point-source.prm quotes it).
"""
import argparse

import numpy as np


def k0_table():
    """K0 on a logarithmic grid of x, from its integral, for interpolation
    in log K0 (smooth: relative error below 1e-8 on the grid used)."""
    x = np.logspace(-3, np.log10(60), 4000)
    t = np.linspace(0, 12, 4001)
    values = np.array([np.trapz(np.exp(-xi * np.cosh(t)), t) for xi in x])
    return np.log(x), np.log(values)


LOG_X, LOG_K0 = k0_table()


def k0(x):
    return np.exp(np.interp(np.log(x), LOG_X, LOG_K0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half-width", type=float, default=500)
    parser.add_argument("--decay-length", type=float, default=100)
    parser.add_argument("--annulus", type=float, nargs=2, default=[50, 400])
    parser.add_argument("--images", type=int, default=4)
    args = parser.parse_args()
    L, ell = args.half_width, args.decay_length
    # A polar midpoint grid on the annulus, weights r dr dθ.
    n = 200
    r0, r1 = args.annulus
    r = r0 + (np.arange(n) + 0.5) * (r1 - r0) / n
    theta = (np.arange(4 * n) + 0.5) * 2 * np.pi / (4 * n)
    R, T = np.meshgrid(r, theta, indexing="ij")
    x, y = R * np.cos(T), R * np.sin(T)
    w = R * (r1 - r0) / n * 2 * np.pi / (4 * n)
    plane = k0(np.hypot(x, y) / ell)
    box = plane.copy()
    for m in range(-args.images, args.images + 1):
        for k in range(-args.images, args.images + 1):
            if m or k:
                box += k0(np.hypot(x - 2 * m * L, y - 2 * k * L) / ell)
    distance = np.sqrt(np.sum(w * (box - plane) ** 2) / np.sum(w * box ** 2))
    print(f"walls at ±{L:g} µm, ℓ = {ell:g} µm, annulus {r0:g}-{r1:g} µm: "
          f"relative L2 distance between the box and the unbounded plane {distance:.3e}")


if __name__ == "__main__":
    main()
