"""Speed of the FE wheel's axisymmetric BEM (railbeam.noise.wheel_radiation_bem), on ONE core.

One (n, f) solve of the 920 mm wheel (180 elements, 16 CHIEF points, every mode of the order as
right-hand sides) against baselines run in the same process:

* the dense least-squares solve alone (the matrices given): the floor of any (n, f) solve;
* the matrices of one order assembled alone (no sharing of the kernel evaluation over orders);
* the shared assembly: the kernel evaluated once per frequency for all orders (what the cache
  uses), per order.

Then the whole cache (57 frequencies, every order) is estimated from the shared per-frequency
time (``--full`` runs it). Run: ``python benchmarks/bench_wheel_bem.py [--freq 2000 6300]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402


def _best(fn, repeat: int) -> float:
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--freq", type=float, nargs="+", default=[2000.0, 6300.0])
    ap.add_argument("--order", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--full", action="store_true")
    args = ap.parse_args()

    from railbeam.noise import bem_axi as B
    from railbeam.noise import wheel_radiation_bem as R
    from railbeam.noise.radiation import C_AIR

    t0 = time.perf_counter()
    bm = R.bem_wheel_modes()
    print(f"FE re-solve and mode velocities: {time.perf_counter() - t0:.2f} s "
          f"({bm.n.size} modes, {len(bm.elements)} elements, orders {bm.orders})")
    el, n = bm.elements, args.order
    cp = B.default_chief_points(el, 16)
    v = bm.vn[:, bm.n == n]
    for f in args.freq:
        k = 2 * np.pi * f / C_AIR
        ops = B.operators(el, k, bm.orders, cp)
        t_solve = _best(lambda k=k, o=ops[n]: B.solve_surface_pressure(el, v, k, n, cp, ops=o),
                        args.repeat)
        t_one = _best(lambda k=k: B.operators(el, k, [n], cp), args.repeat)
        t_all = _best(lambda k=k: B.operators(el, k, bm.orders, cp), args.repeat)
        shared = t_all / len(bm.orders) + t_solve
        alone = t_one + t_solve
        print(f"f = {f:g} Hz, n = {n} ({v.shape[1]} modes): dense solve alone {1e3 * t_solve:.1f} "
              f"ms; one (n, f) solve with its own assembly {1e3 * alone:.0f} ms "
              f"({alone / t_solve:.0f} x the solve); with the shared assembly "
              f"{1e3 * shared:.0f} ms per order ({shared / t_solve:.0f} x the solve, "
              f"{alone / shared:.1f} x faster than alone); all {len(bm.orders)} orders "
              f"{t_all + len(bm.orders) * t_solve:.2f} s")
    grid = R.default_freq_grid_hz()
    if args.full:
        t0 = time.perf_counter()
        R.solve_radiation(bm, grid)
        print(f"the cache's {grid.size} frequencies: {time.perf_counter() - t0:.1f} s")
    else:
        print(f"the cache's {grid.size} frequencies: run with --full (the highest frequency "
              "bounds the per-frequency time)")


if __name__ == "__main__":
    main()
