"""Speed of the pass-by (microphone) model: the whole Niederwangen trial, one core.

The job (issue 27, "the whole trial with the microphone model <= 30 s on one core after
caching"): the chain's track part of the four sections is cached first (timed separately: the
fitted tracks from the data caches, :func:`railbeam.noise.chain.track_response`); then, fresh
models each repeat, every pass-by of ``niederwangen_passby.csv`` over B5, B4, B3 and B2 at each
section's speed: the chain's powers (:func:`railbeam.noise.chain.predict`), every wheel of the
train, both rails, the four source types, the section's boundary microphone, the reflecting
ballast, and the full-interval band Leq (:func:`railbeam.noise.passby_trial.trial_levels`).

Baseline in the same process: a looped pass-by of ONE pass-by over B5 -- a Python loop over
time steps (20 ms) and over the wheel-rail contacts, each line source summed element by element
over +-40 m around its wheel (0.1 m), the exposure by the trapezoidal rule. It is an independent
second method for eq. P1 (the script prints the largest band difference) and the ratio is per
pass-by: the vectorised job's time for that one pass-by (model set-up included) against the
loop's.

Run: ``python benchmarks/bench_passby.py [--repeat 3]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402


def looped(model, powers, ax, dt_s: float = 0.02, half_window_m: float = 40.0,  # type: ignore[no-untyped-def]
           step_m: float = 0.1) -> dict[str, np.ndarray]:
    """The baseline: loops over time steps and contacts, element sums, trapezoidal rule."""
    from railbeam.noise.passby import point_transfer
    from railbeam.noise.radiation import C_AIR

    t = np.arange(ax.interval_s[0], ax.interval_s[1] + dt_s / 2, dt_s)
    k = 2 * np.pi * model.band_hz / C_AIR
    mic = np.array([0.0, model.microphone.distance_m, model.microphone.height_m])
    xs = np.arange(-half_window_m, half_window_m + step_m / 2, step_m)
    out = {}
    for name, w in powers.items():
        src = model.sources[name]
        p2 = np.zeros((model.band_hz.size, t.size))
        for it, tt in enumerate(t):
            for rail, y in (("near", 0.0), ("far", -model.rail_spacing_m)):
                for ta, va in zip(ax.time_s, ax.speed_m_s, strict=True):
                    xw = va * (tt - ta)
                    if src.kind == "point":
                        pts = np.array([[xw, y, src.height_m]])
                        dens = np.ones((1, 1))
                        wgt = 1.0
                    else:
                        pts = np.stack([xw + xs, np.full_like(xs, y),
                                        np.full_like(xs, src.height_m)], axis=-1)
                        beta = model._decay[rail][src.decay][:, None]
                        dens = beta / 2 * np.exp(-beta * np.abs(xs))
                        wgt = step_m
                    direct, image = src.radiation(model.ground.image_factor > 0)
                    kern = point_transfer(pts, mic, direct, k)
                    if image:
                        img = pts.copy()
                        img[:, 2] = -2 * model.ground.depth_m - src.height_m

                        def d_img(n, kk, _d=direct):  # type: ignore[no-untyped-def]
                            return _d(n * np.array([1.0, 1.0, -1.0]), kk)
                        kern = kern + point_transfer(img, mic, d_img, k)
                    p2[:, it] += (kern * dens).sum(axis=-1) * wgt
        gain = 10 ** (model.microphone.boundary_gain_db / 10)
        out[name] = np.asarray(w) * gain * np.trapezoid(p2, t, axis=1)
    return out


def main() -> None:
    """Time the job and the baseline, print the ratios."""
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from threadpoolctl import threadpool_limits

    from railbeam.noise.chain import predict, track_response
    from railbeam.noise.effects import load_section_tracks
    from railbeam.noise.excitation import load_rail_roughness
    from railbeam.noise.passby_trial import section_model, trial_levels
    from railbeam.noise.train import axles
    from railbeam.noise.trial import load_passbys
    from railbeam.track.model import TrackModel

    with threadpool_limits(1):
        t0 = time.perf_counter()
        tracks = load_section_tracks()
        responses = {s: track_response(TrackModel(p)) for s, p in tracks.items()}
        rough = {s: load_rail_roughness(s) for s in responses}
        t_cache = time.perf_counter() - t0
        pb = load_passbys()
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            levels = trial_levels(responses, rough, pb)
            times.append(time.perf_counter() - t0)
        n_jobs = sum(v.passby.size for v in levels.values())
        t_job = min(times)
        print(f"cache (4 track responses): {t_cache:.2f} s")
        print(f"whole trial, microphone model: {t_job:.2f} s for {n_jobs} pass-by x section "
              f"(target <= 30 s): {t_job / n_jobs * 1e3:.1f} ms each")

        # baseline: one pass-by over B5, looped
        i = 0
        pid, sec = int(pb.passby[i]), "B5"
        pred = predict(responses[sec], rough[sec], pb.speed_of(sec)[i:i + 1] / 3.6)
        powers = {c: w[0] for c, w in pred.power_w.items()}
        ax = axles(pid, sec)
        t0 = time.perf_counter()
        model = section_model(responses[sec], sec)
        vec = model.exposure(powers, ax.time_s, ax.speed_m_s, ax.interval_s).exposure_pa2s
        t_vec = time.perf_counter() - t0
        t0 = time.perf_counter()
        base = looped(model, powers, ax)
        t_loop = time.perf_counter() - t0
        diff = max(float(np.max(np.abs(10 * np.log10(vec[c] / base[c])))) for c in vec)
        print(f"one pass-by (id {pid}, {ax.time_s.size} axles, {sec}): vectorised {t_vec:.3f} s "
              f"(model set-up included), looped {t_loop:.1f} s: ratio {t_loop / t_vec:.0f}x; "
              f"largest band difference {diff:.3f} dB")


if __name__ == "__main__":
    main()
