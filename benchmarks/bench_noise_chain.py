"""Speed of the rolling-noise chain with its defaults against the previous defaults, one core.

The chain's defaults (:func:`railbeam.noise.chain.track_response`): the FE wheel
(``Contact(wheel="fe")``) radiating by its axisymmetric-BEM efficiencies
(``FEWheel.radiation="bem"``), the coupled vertical-lateral contact
(``interaction_model="coupled"``, :func:`railbeam.noise.coupled_chain.fine_interaction`), the
rail's 2D BEM radiation (``Radiators(rail_model="bem")``) and 1600 interaction frequencies per
band. Baseline in the same process: the previous defaults -- the ring wheel
(``Contact(wheel="modal")``), the equivalent cylinder (``Radiators(rail_model="cylinder")``),
the scalar vertical interaction and 400 frequencies per band. Three jobs, each timed for both:

(a) the track's part of B5 (:func:`railbeam.noise.chain.track_response` of
    ``load_section_tracks()["B5"]``, a fresh ``TrackModel`` each repeat; the FE wheel's cached
    tables are read once per process, outside the timing);
(b) :func:`railbeam.noise.chain.predict` of all B5 pass-bys at their speeds, the response cached;
(c) the whole trial at the microphones (:func:`railbeam.noise.passby_trial.trial_levels`: every
    pass-by over B5, B4, B3 and B2, each section's own roughness, responses cached; issue 27's
    target: <= 30 s on one core after caching).

Run: ``python benchmarks/bench_noise_chain.py [--repeat 3]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Any  # noqa: E402


def _best(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """The shortest of ``repeat`` runs [s] and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    """Time the three jobs with the defaults and with the previous defaults, print the ratios."""
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from threadpoolctl import threadpool_limits

    from railbeam.noise.chain import Radiators, predict, track_response
    from railbeam.noise.effects import load_section_tracks
    from railbeam.noise.excitation import load_rail_roughness
    from railbeam.noise.interaction import Contact
    from railbeam.noise.passby_trial import trial_levels
    from railbeam.noise.trial import load_passbys
    from railbeam.track.model import TrackModel

    old = {"contact": Contact(wheel="modal"), "radiators": Radiators(rail_model="cylinder"),
           "interaction_model": "vertical", "wheel_points_per_band": 400}
    variants: dict[str, dict[str, Any]] = {"defaults": {}, "previous": old}

    with threadpool_limits(1):
        tracks = load_section_tracks()
        rough = {s: load_rail_roughness(s) for s in tracks}
        pb = load_passbys()
        for kw in variants.values():  # read the FE wheel's and the BEM caches once
            track_response(TrackModel(tracks["B5"]), **kw)
        t_a, resp, responses = {}, {}, {}
        for name, kw in variants.items():
            t_a[name], resp[name] = _best(lambda kw=kw: track_response(
                TrackModel(tracks["B5"]), **kw), args.repeat)
            responses[name] = {s: (resp[name] if s == "B5" else
                                   track_response(TrackModel(p), **kw))
                               for s, p in tracks.items()}
        speeds = pb.speed_of("B5") / 3.6
        t_b = {n: _best(lambda r=r: predict(r, rough["B5"], speeds), args.repeat)[0]
               for n, r in resp.items()}
        t_c = {n: _best(lambda r=r: trial_levels(r, rough, pb), args.repeat)[0]
               for n, r in responses.items()}
    n_jobs = pb.passby.size * len(tracks)
    print(f"(a) track_response of B5: defaults {t_a['defaults']:.2f} s, previous defaults "
          f"{t_a['previous']:.2f} s: ratio {t_a['defaults'] / t_a['previous']:.1f}x")
    print(f"(b) predict, {speeds.size} B5 pass-bys (response cached): defaults "
          f"{1e3 * t_b['defaults']:.2f} ms, previous {1e3 * t_b['previous']:.2f} ms: ratio "
          f"{t_b['defaults'] / t_b['previous']:.2f}x")
    print(f"(c) the whole trial at the microphones ({n_jobs} pass-by x section, responses "
          f"cached): defaults {t_c['defaults']:.2f} s, previous {t_c['previous']:.2f} s: ratio "
          f"{t_c['defaults'] / t_c['previous']:.2f}x (issue 27: <= 30 s on one core: "
          f"{'met' if t_c['defaults'] <= 30 else 'NOT met'})")


if __name__ == "__main__":
    main()
