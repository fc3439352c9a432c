"""The FE wheel's BEM radiation for chapter 13 (book only; issue 25 point 2).

Tables from :mod:`railbeam.noise.wheel_radiation_bem` (the axisymmetric BEM efficiencies, cache
``data/wheel_fe_920_radiation.csv``) beside the multipole model of
:mod:`railbeam.noise.wheel_radiation`, and the FE wheel's power per unit roughness per axle on
B5's fitted track (the chapter's, :func:`railbeam_book.noise_links.b5_track`) with either set of
efficiencies against CNOSSOS-EU L_H,VEH of the 920 mm wheel
(:func:`railbeam.noise.wheel_bem_chain.cnossos_comparison`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from railbeam.noise.wheel_bem_chain import cnossos_comparison
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.noise.wheel_radiation import WheelRadiator
from railbeam.noise.wheel_radiation_bem import bem_efficiency, rigid_efficiencies

#: the modes of the efficiency table: (n, family)
NAMED_MODES = ((0, "axial-0"), (1, "axial-0"), (2, "axial-0"), (3, "axial-0"), (2, "axial-1"),
               (0, "radial"), (1, "radial"), (2, "radial"))


def bem_sigma_table(freq_hz: tuple[float, ...] = (500.0, 1000.0, 2000.0)) -> pd.DataFrame:
    """The efficiencies of named modes and rigid-body motions: BEM beside the multipole model."""
    wm, rad = FEWheel().wheel_modes(), WheelRadiator()
    f = np.asarray(freq_hz, dtype=float)
    s = bem_efficiency(f, wm)
    rows = []
    for n, fam in NAMED_MODES:
        j = next(i for i in range(wm.size) if wm.n[i] == n and wm.family[i] == fam)
        name = f"n = {n}, {fam} ({wm.freq_hz[j]:.0f} Hz)"
        rows.append((name, s[:, j], rad.efficiency(fam, n, f)))
    sv, sl = rigid_efficiencies(f)
    rows.append(("rigid vertical", sv, rad.efficiency("radial", 1, f)))
    rows.append(("rigid lateral", sl, rad.efficiency("axial-0", 0, f)))
    out: dict[str, list] = {"mode": [r[0] for r in rows]}
    for i, fi in enumerate(f):
        out[f"BEM {fi:g} Hz"] = [round(float(r[1][i]), 3) for r in rows]
        out[f"multipole {fi:g} Hz"] = [round(float(r[2][i]), 3) for r in rows]
    return pd.DataFrame(out)


def wheel_cnossos_bem_table(lo_hz: float = 500.0, hi_hz: float = 5000.0) -> pd.DataFrame:
    """Per band: the FE wheel per axle with multipole and BEM sigma, CNOSSOS-EU, differences."""
    from railbeam_book.noise_links import b5_track

    c = cnossos_comparison(lo_hz, hi_hz, b5_track())
    return pd.DataFrame({
        "band [Hz]": np.asarray(c["band_hz"]).astype(int),
        "multipole": np.round(c["multipole_db"], 1), "BEM": np.round(c["bem_db"], 1),
        "CNOSSOS-EU": np.round(c["cnossos_db"], 1),
        "multipole - CNOSSOS": np.round(c["multipole_minus_cnossos_db"], 1),
        "BEM - CNOSSOS": np.round(c["bem_minus_cnossos_db"], 1)}).astype(object)
