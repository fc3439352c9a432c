"""Chapter 13, "The wheel and the rail as radiators" (book only; issue 25).

The links of the rolling-noise chain computed from geometry, each beside its check: the
axisymmetric FE wheel (:mod:`railbeam.noise.wheel_fe`, its cached modes
``data/wheel_fe_920_modes.csv``), its radiation (:mod:`railbeam.noise.wheel_radiation_bem`,
the axisymmetric BEM; the multipole model of :mod:`railbeam.noise.wheel_radiation` beside
it), the rail's 2D BEM efficiencies of 60E1
(:mod:`railbeam.noise.rail_radiation`, cache ``data/rail_radiation_60e1.csv``) against the
equivalent cylinder, the Hertzian ellipse and its contact filters against CNOSSOS-EU A3
(:mod:`railbeam.noise.contact`), the coupled vertical-lateral contact
(:mod:`railbeam.noise.coupled_chain`) on B5's fitted track, the wheel against CNOSSOS-EU by
contact offset, and B5's spectral shape with the first and the default links (the static
control of the web and the damping is :mod:`railbeam_book.wheel_explorer`).
"""

from __future__ import annotations

import csv
from functools import lru_cache
from typing import Any

import numpy as np
import pandas as pd

from railbeam._data import data_file
from railbeam.core.decay import third_octave_bands
from railbeam.noise.chain import Radiators, TrackNoiseResponse, track_response
from railbeam.noise.cnossos import PER_AXLE_DB, wheel_transfer_db
from railbeam.noise.contact import filter_comparison, hertz_ellipse
from railbeam.noise.coupled_chain import CoupledTrackResponse, coupled_track_response
from railbeam.noise.interaction import Contact
from railbeam.noise.radiation import C_AIR, cylinder_efficiency
from railbeam.noise.rail_radiation import load_cache
from railbeam.noise.wheel_fe_modes import FEWheel, read_modes
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import WheelRadiator
from railbeam.track.model import TrackModel
from railbeam_book import noise_chapter as nc
from railbeam_book.static_figures import COLOURS

#: the bands of the rail-efficiency table (issue 25's closing note)
SIGMA_BANDS_HZ = (250.0, 500.0, 1000.0, 2000.0)
#: the speed of the contact-filter table [km/h] (B5's median pass-by speed)
FILTER_SPEED_KMH = 135.0
FAMILY_LABELS = {"axial-0": "axial, 0 nodal circles", "axial-1": "axial, 1 nodal circle",
                 "radial": "radial"}


@lru_cache(maxsize=1)
def fe_wheel() -> FEWheel:
    """The default FE wheel (the cached 920 mm straight-web wheel)."""
    return FEWheel()


def _family(fam: str, circles: int) -> str:
    return f"axial-{min(int(circles), 2)}" if fam == "axial" else fam


def fe_modes_table(n_max: int = 6) -> pd.DataFrame:
    """The FE wheel's lowest frequency [Hz] per order n and family (n = 0..n_max)."""
    t = read_modes()
    rows = []
    for n in range(n_max + 1):
        row: dict[str, Any] = {"n": n}
        for fam, lab in FAMILY_LABELS.items():
            sel = (t.n == n) & np.array([_family(f, c) == fam for f, c in
                                         zip(t.family, t.nodal_circles, strict=True)])
            row[lab] = f"{t.freq_hz[sel].min():.0f}" if sel.any() else "-"
        rows.append(row)
    return pd.DataFrame(rows).astype(object)


def fe_vs_3d() -> tuple[float, int]:
    """(largest relative difference, number of modes): 3D quarter wheel against axisymmetric."""
    with open(data_file("wheel_fe3d_920_modes.csv"), encoding="utf-8") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    rel = [abs(float(r["frequency_3d_hz"]) / float(r["frequency_axisymmetric_hz"]) - 1)
           for r in rows]
    return max(rel), len(rel)


def plot_fe_wheel() -> Any:
    """Figure: (a) the wheel's section mesh and contact point; (b) its contact receptances."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    from railbeam.noise.wheel import ModalWheel
    from railbeam.noise.wheel_geometry import load_wheel_geometry

    g = load_wheel_geometry()
    pts, cells = g.mesh(0.008)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True,
                               gridspec_kw={"width_ratios": [1, 1.6]})
    polys = [pts[:, c].T[:, ::-1] * 1e3 for c in cells.T]  # (z, r) in mm
    a.add_collection(PolyCollection(polys, facecolor="0.92", edgecolor="0.4", lw=0.3))
    a.plot(1e3 * g.contact_z_m, 1e3 * g.contact_radius_m, "o", color=COLOURS["vermillion"],
           label="contact")
    a.set_xlim(-40, 180)
    a.set_ylim(0, 500)
    a.set_aspect("equal")
    a.set_xlabel("z (axial) [mm]")
    a.set_ylabel("r [mm]")
    a.set_title(f"(a) section mesh, {cells.shape[1]} quadratic quads")
    a.legend(fontsize=9, loc="lower right")
    f = np.geomspace(100, 6000, 4000)
    h = fe_wheel().receptance_matrix(f)
    for (i, j), lab, col in (((0, 0), "FE, radial", COLOURS["blue"]),
                             ((1, 1), "FE, axial", COLOURS["orange"]),
                             ((0, 1), "FE, cross", COLOURS["green"])):
        b.loglog(f, np.abs(h[:, i, j]), color=col, lw=0.9, label=lab)
    b.loglog(f, np.abs(ModalWheel().receptance(f)), "k--", lw=0.8, label="ring wheel, radial")
    b.axhline(1 / Contact().stiffness_n_per_m, color=COLOURS["sky"], ls=":",
              label="contact, 1/k_H")
    b.set_ylim(1e-12, 1e-5)
    b.set_xlabel("Frequency [Hz]")
    b.set_ylabel("|receptance| [m/N]")
    b.set_title("(b) contact receptances (600 kg rigid-body line)")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8, ncol=2)
    return fig


@lru_cache(maxsize=1)
def b5_track() -> TrackModel:
    """B5's fitted track (as the chapter's, :func:`railbeam_book.noise_chapter.b5_fit`)."""
    return TrackModel(nc.b5_fit().params)


@lru_cache(maxsize=2)
def coupled_b5(wheel: str = "fe") -> CoupledTrackResponse:
    """The coupled contact on B5 per unit roughness: the FE wheel ("fe") or the ring ("ring")."""
    contact = Contact(modal_wheel=fe_wheel()) if wheel == "fe" else Contact(wheel="modal")
    return coupled_track_response(b5_track(), contact)


def per_axle_db(w_per_r2: np.ndarray) -> np.ndarray:
    """10 lg(2 W / r^2) + the CNOSSOS unit (dB re 1 pW for 0 dB re 1 um, per axle)."""
    return np.asarray(10 * np.log10(np.asarray(w_per_r2, float)) + PER_AXLE_DB)


def wheel_cnossos_table(lo_hz: float = 500.0, hi_hz: float = 5000.0) -> pd.DataFrame:
    """Per band: the FE and ring wheels' power per unit roughness per axle vs L_H,VEH 920 mm."""
    fe, ring = coupled_b5("fe"), coupled_b5("ring")
    band = fe.bands.nominal_hz
    keep = (band >= lo_hz * (1 - 1e-9)) & (band <= hi_hz * (1 + 1e-9))
    c = wheel_transfer_db(band, 920)
    ours = per_axle_db(fe.wheel_power_per_r2)
    return pd.DataFrame({
        "band [Hz]": band[keep].astype(int), "FE wheel": np.round(ours[keep], 1),
        "ring wheel": np.round(per_axle_db(ring.wheel_power_per_r2)[keep], 1),
        "CNOSSOS-EU": np.round(c[keep], 1),
        "FE - CNOSSOS": np.round((ours - c)[keep], 1)}).astype(object)


def plot_wheel_power() -> Any:
    """Figure: the wheel's radiation efficiencies and its power per unit roughness.

    (a) the efficiencies by family (multipole model); (b) the FE wheel's power per unit
    roughness per axle by family on B5, the ring wheel and CNOSSOS-EU.
    """
    import matplotlib.pyplot as plt

    rad = WheelRadiator()
    f = np.geomspace(100, 5000, 300)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    cols = [COLOURS[k] for k in ("blue", "orange", "green", "purple", "vermillion")]
    for n, col in zip(range(5), cols, strict=True):
        a.loglog(f, rad.efficiency("axial-0", n, f), color=col, label=f"axial, n = {n}")
        a.loglog(f, rad.efficiency("radial", n, f), "--", color=col, lw=0.8)
    a.set_ylim(1e-4, 2)
    a.set_title("(a) efficiency (solid axial, dashed radial)")
    a.set_ylabel("sigma [-]")
    fe, ring = coupled_b5("fe"), coupled_b5("ring")
    band = fe.bands.nominal_hz
    b.semilogx(band, per_axle_db(fe.wheel_power_per_r2), "-s", ms=3, color=COLOURS["purple"],
               label="FE wheel, total")
    for fam, col in zip(("axial-0", "axial-1", "radial"), cols, strict=False):
        if fam in fe.wheel_power_by_family:
            b.semilogx(band, per_axle_db(np.maximum(fe.wheel_power_by_family[fam], 1e-30)),
                       ":", color=col, label=f"FE, {FAMILY_LABELS[fam]}")
    b.semilogx(band, per_axle_db(ring.wheel_power_per_r2), "--", color="0.4",
               label="ring wheel")
    b.semilogx(band, wheel_transfer_db(band, 920), "k-o", ms=3,
               label="CNOSSOS-EU L_H,VEH 920 mm")
    b.set_ylim(40, 130)
    b.set_title("(b) wheel power per unit roughness per axle, B5")
    b.set_ylabel("L_H [dB]")
    for ax in (a, b):
        ax.set_xlabel("Frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    return fig


def rail_sigma() -> dict[str, np.ndarray]:
    """The BEM efficiencies of 60E1 (cache) and the equivalent cylinders' on the same grid."""
    c = load_cache()
    r = Radiators()
    k = 2 * np.pi * c["freq_hz"] / C_AIR
    return {**c, "cylinder_vertical": cylinder_efficiency(k * r.rail_radius_vertical_m),
            "cylinder_lateral": cylinder_efficiency(k * r.rail_radius_lateral_m)}


def rail_sigma_table(bands_hz: tuple[float, ...] = SIGMA_BANDS_HZ) -> pd.DataFrame:
    """The sigma of 60E1 (BEM, free and over a reflecting plane) and of the cylinders at bands."""
    s = rail_sigma()
    lf = np.log(s["freq_hz"])
    rows = []
    for fb in bands_hz:
        at = {k: float(np.interp(np.log(fb), lf, v)) for k, v in s.items() if k != "freq_hz"}
        rows.append([f"{fb:g}", *(f"{at[k]:.3f}" for k in (
            "sigma_vertical_free", "sigma_vertical_reflecting", "cylinder_vertical",
            "sigma_lateral_free", "sigma_lateral_reflecting", "cylinder_lateral"))])
    return pd.DataFrame(rows, columns=["band [Hz]", "vert. BEM free", "vert. BEM refl.",
                                       "vert. cylinder", "lat. BEM free", "lat. BEM refl.",
                                       "lat. cylinder"]).astype(object)


def plot_rail_sigma() -> Any:
    """Figure: sigma_v and sigma_l of 60E1 (BEM) against the equivalent cylinders (eq. N8)."""
    import matplotlib.pyplot as plt

    s = rail_sigma()
    r = Radiators()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.0), constrained_layout=True, sharey=True)
    for ax, d, rad in ((axes[0], "vertical", r.rail_radius_vertical_m),
                       (axes[1], "lateral", r.rail_radius_lateral_m)):
        ax.loglog(s["freq_hz"], s[f"sigma_{d}_free"], color=COLOURS["blue"],
                  label="60E1, BEM, free field")
        ax.loglog(s["freq_hz"], s[f"sigma_{d}_reflecting"], color=COLOURS["orange"],
                  label="60E1, BEM, reflecting plane")
        ax.loglog(s["freq_hz"], s[f"cylinder_{d}"], "k--",
                  label=f"cylinder, a = {1e3 * rad:.0f} mm (eq. N8)")
        ax.set_title(f"({'a' if d == 'vertical' else 'b'}) {d}")
        ax.set_xlabel("Frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("sigma [-]")
    axes[0].set_ylim(1e-3, 5)
    return fig


def contact_summary() -> dict[str, float]:
    """The default contact: circle (eq. N6) and Hertzian ellipse, in mm and GN/m."""
    c = Contact()
    e = hertz_ellipse(c.wheel_load_n, c.wheel_radius_m, c.rail_head_radius_m)
    return {"circle_radius_mm": 1e3 * c.patch_radius_m,
            "circle_stiffness_gn_per_m": c.stiffness_n_per_m / 1e9,
            "along_mm": 1e3 * e.semi_axis_along_m, "across_mm": 1e3 * e.semi_axis_across_m,
            "ellipse_stiffness_gn_per_m": e.stiffness_n_per_m / 1e9}


def filter_table(speed_kmh: float = FILTER_SPEED_KMH, lo_hz: float = 500.0,
                 hi_hz: float = 5000.0) -> pd.DataFrame:
    """The contact filters per band [dB] at ``speed_kmh``: circle, ellipse, distributed, A3."""
    b = third_octave_bands(lo_hz, hi_hz)
    fcmp = filter_comparison(b.nominal_hz, speed_kmh / 3.6)
    return pd.DataFrame({"band [Hz]": b.nominal_hz.astype(int),
                         "wavelength [mm]": np.round(1e3 * fcmp.wavelength_m, 1),
                         "circle": np.round(fcmp.circle_db, 1),
                         "ellipse": np.round(fcmp.ellipse_db, 1),
                         "distributed": np.round(fcmp.distributed_db, 1),
                         "CNOSSOS A3": np.round(fcmp.a3_db, 1)}).astype(object)


def lateral_table(bands_hz: tuple[float, ...] = (250.0, 500.0, 1000.0, 2000.0, 4000.0)
                  ) -> pd.DataFrame:
    """The coupled contact on B5 (FE wheel): lateral over vertical, per band [dB]."""
    r = coupled_b5("fe")
    band = r.bands.nominal_hz
    rows = []
    for fb in bands_hz:
        i = int(np.argmin(np.abs(band - fb)))
        rows.append([f"{band[i]:g}",
                     f"{10 * np.log10(r.force2['lateral'][i] / r.force2['vertical'][i]):.1f}",
                     f"{10 * np.log10(r.rail_v2['lateral'][i] / r.rail_v2['vertical'][i]):.1f}",
                     f"{10 * np.log10(r.wheel_v2['axial'][i] / r.wheel_v2['radial'][i]):.1f}"])
    return pd.DataFrame(rows, columns=["band [Hz]", "F_lat / F_vert", "rail lat. / vert.",
                                       "wheel axial / radial"]).astype(object)


def offset_table(offsets_mm: tuple[float, ...] = (0.0, 10.0, 20.0, 30.0),
                 lo_hz: float = 500.0, hi_hz: float = 5000.0) -> pd.DataFrame:
    """The FE wheel minus CNOSSOS-EU L_H,VEH per band [dB] on B5 for contact offsets [mm].

    The coupled contact (the library's default) with the contact ``offsets_mm`` from the head
    centre (the default 10 mm among them); the last column the rms over the bands.
    """
    rows = []
    for off in offsets_mm:
        r = coupled_track_response(b5_track(), Contact(contact_offset_m=off / 1e3))
        band = r.bands.nominal_hz
        keep = (band >= lo_hz * (1 - 1e-9)) & (band <= hi_hz * (1 + 1e-9))
        d = (per_axle_db(r.wheel_power_per_r2) - wheel_transfer_db(band, 920))[keep]
        rows.append([f"{off:g}", *(f"{x:+.1f}" for x in d),
                     f"{float(np.sqrt(np.mean(d**2))):.1f}"])
    cols = ["offset [mm]", *(f"{b:g}" for b in band[keep]), "rms"]
    return pd.DataFrame(rows, columns=cols).astype(object)


@lru_cache(maxsize=1)
def b5_default_response() -> TrackNoiseResponse:
    """B5's chain response with the library's default links (FE wheel, BEM rail, coupled)."""
    return track_response(b5_track())


def b5_shape_before_after() -> tuple[pd.DataFrame, float, float]:
    """B5's spectral shape per band: measured, the first links, the default links.

    Returns:
        (table, rms of the first links, rms of the default links) [dB]; the table's columns
        the band, the measured and both modelled mean shapes (dB re the A-weighted total over
        160 Hz - 5 kHz, mean over the pass-bys) and the dominant component of each.
    """
    first = nc.shape_comparison()
    new = nc.shape_comparison(response=b5_default_response())
    t = pd.DataFrame({"band [Hz]": first.band_hz.astype(int),
                      "measured": np.round(first.measured.mean(axis=0), 1),
                      "first links": np.round(first.predicted.mean(axis=0), 1),
                      "dominant (first)": first.dominant,
                      "default links": np.round(new.predicted.mean(axis=0), 1),
                      "dominant (default)": new.dominant}).astype(object)
    return t, first.rms_db, new.rms_db


def sphere_checks(n_elements: int = 64, ka: tuple[float, ...] = (0.1, 0.3, 1.0, 2.0, 4.0, 7.0,
                                                                   10.0)) -> dict[str, float]:
    """The axisymmetric BEM on a sphere: max relative error of sigma against eq. (R2).

    A sphere of radius 1 m (``n_elements`` equal chords pole to pole) whose normal velocity is
    the spherical harmonic P_l^m(cos theta) cos(m phi), (l, m) = (0, 0), (1, 0), (1, 1), (2, 2),
    radiates with sigma_l of :func:`railbeam.noise.wheel_radiation.sphere_efficiency` exactly.
    """
    from scipy.special import lpmv

    from railbeam.noise import bem_axi
    from railbeam.noise.wheel_radiation import sphere_efficiency

    t = np.linspace(-np.pi / 2, np.pi / 2, n_elements + 1)
    v = np.c_[np.cos(t), np.sin(t)]
    v[[0, -1], 0] = 0.0
    el = bem_axi.polyline_elements(v, 10.0)
    cp = bem_axi.default_chief_points(el)
    mid = el.midpoint
    k = np.asarray(ka, dtype=float)
    out = {}
    for ell, m in ((0, 0), (1, 0), (1, 1), (2, 2)):
        vn = np.asarray(lpmv(m, ell, mid[:, 1] / np.hypot(*mid.T)))
        sig = np.array([bem_axi.radiation_efficiency(
            el, bem_axi.solve_surface_pressure(el, vn, x, m, cp), vn, m) for x in k])
        out[f"({ell}, {m})"] = float(np.max(np.abs(sig / sphere_efficiency(ell, k) - 1)))
    return out


def bem_efficiency_of(modes: WheelModes, freq_hz: np.ndarray) -> np.ndarray:
    """The BEM efficiencies for the explorer's wheels (:func:`wheel_bem_cache.matched_efficiency`).

    The cached wheel's own; for another web thickness each mode takes the cached mode's of the
    same order and family nearest in frequency (an approximation, stated in the chapter).
    """
    from railbeam.noise.wheel_bem_cache import matched_efficiency

    return matched_efficiency(np.asarray(freq_hz, float), modes)


def checks() -> dict[str, float]:
    """The links' checks, measured now.

    The rail BEM's circle, the FE wheel against 3D, the contact's semi-axes and stiffness
    against the grid solution of the contact.
    """
    from railbeam.noise.hertz_reference import numerical_contact
    from railbeam.noise.rail_radiation import circle_check_max_rel

    c = Contact()
    e_star = 2.1e11 / (2 * (1 - 0.3**2))
    grid = numerical_contact(c.wheel_load_n, 1 / (2 * c.wheel_radius_m),
                             1 / (2 * c.rail_head_radius_m), e_star, (0.012, 0.010), (96, 96))
    s = contact_summary()
    rel3d, n3d = fe_vs_3d()
    return {"rail_circle_max_rel": circle_check_max_rel(), "wheel_fe_vs_3d_max_rel": rel3d,
            "wheel_fe_vs_3d_modes": float(n3d),
            "along_vs_grid_rel": s["along_mm"] / (1e3 * grid.semi_axis_along_m) - 1,
            "across_vs_grid_rel": s["across_mm"] / (1e3 * grid.semi_axis_across_m) - 1,
            "stiffness_vs_grid_rel": s["ellipse_stiffness_gn_per_m"] * 1e9
            / grid.stiffness_n_per_m - 1}
