"""Speed of the pass-by with the rail's BEM directivity against the cos^2 / sin^2 patterns.

The job: every pass-by of ``niederwangen_passby.csv`` over B5, B4, B3 and B2 through the
microphone model (:func:`railbeam.noise.passby_trial.section_levels`, fresh models each repeat,
so the tables C(u) -- where the directivities are evaluated -- are rebuilt), once with the
default rail sources (``rail_directivity="bem"``: the tabulated 60E1 patterns interpolated in
angle and frequency, :func:`railbeam.noise.passby_directivity.rail_bem_directivity`) and once
with ``rail_directivity="cylinder"`` (the closed-form patterns), in the same process. The
chain's track responses are cached first (not timed). Also timed: one evaluation of each
directivity on the model's grid (8001 directions x the bands).

Run: ``python benchmarks/bench_passby_directivity.py [--repeat 3]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402


def main() -> None:
    """Time the trial with both rail directivities, print the ratio."""
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from threadpoolctl import threadpool_limits

    from railbeam.noise.chain import track_response
    from railbeam.noise.effects import load_section_tracks
    from railbeam.noise.excitation import load_rail_roughness
    from railbeam.noise.passby import default_sources, rail_vertical_directivity
    from railbeam.noise.passby_directivity import rail_bem_directivity
    from railbeam.noise.passby_trial import section_levels, section_model
    from railbeam.noise.radiation import C_AIR
    from railbeam.noise.train import load_site
    from railbeam.noise.trial import load_passbys
    from railbeam.track.model import TrackModel

    with threadpool_limits(1):
        responses = {s: track_response(TrackModel(p)) for s, p in load_section_tracks().items()}
        rough = {s: load_rail_roughness(s) for s in responses}
        pb = load_passbys()
        site = load_site()

        def job(rail_directivity: str) -> float:
            t0 = time.perf_counter()
            for s, r in responses.items():
                src = default_sources(site.rail_source_depth_m, site.sleeper_top_depth_m,
                                      r.contact.wheel_radius_m, r.radiators.sleeper_area_m2,
                                      rail_directivity=rail_directivity)
                section_levels(section_model(r, s, sources=src), r, rough[s], s, pb)
            return time.perf_counter() - t0

        t = {v: min(job(v) for _ in range(args.repeat)) for v in ("cylinder", "bem")}
        n = sum(pb.speed_of(s).size for s in responses)
        print(f"whole trial ({n} pass-by x section): cos^2/sin^2 rail {t['cylinder']:.2f} s, "
              f"BEM rail {t['bem']:.2f} s: ratio BEM / cylinder {t['bem'] / t['cylinder']:.2f}")

        x = np.linspace(-200, 200, 8001)
        n_dir = np.stack([-x, np.full_like(x, 2.33), np.full_like(x, 0.786)], axis=-1)
        n_dir /= np.linalg.norm(n_dir, axis=1, keepdims=True)
        k = 2 * np.pi * responses["B5"].band_hz / C_AIR
        bem = rail_bem_directivity("vertical", "reflecting")
        times = {}
        for name, d in (("cylinder", rail_vertical_directivity), ("bem", bem)):
            t0 = time.perf_counter()
            for _ in range(20):
                d(n_dir, k)
            times[name] = (time.perf_counter() - t0) / 20
        print(f"one directivity call ({x.size} directions x {k.size} bands): cylinder "
              f"{times['cylinder'] * 1e3:.2f} ms, BEM {times['bem'] * 1e3:.2f} ms: ratio "
              f"{times['bem'] / times['cylinder']:.1f}")


if __name__ == "__main__":
    main()
