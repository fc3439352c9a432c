"""A ring source of circumferential order n: an exact exterior field for the axisymmetric BEM tests.

p(x) = int_0^2pi G(x, y(phi)) cos(n phi) d phi with G = exp(i k R) / (4 pi R), the source ring at
(r_s, z_s), evaluated at x = (r, 0, z) by the trapezoidal rule in phi (exponentially convergent
for the smooth periodic integrand; independent of railbeam.noise.bem_axi's quadrature), and its
normal derivative dp/dn = n_r dp/dx + n_z dp/dz from the analytic gradient of G.
"""

from __future__ import annotations

import numpy as np


def ring_source_field(x: np.ndarray, nrm: np.ndarray, k: float, n: int,
                      src: tuple[float, float], m: int = 2048) -> tuple[np.ndarray, np.ndarray]:
    """(p, dp/dn) at points x (N, 2) (r, z) with unit normals nrm (N, 2)."""
    ph = 2 * np.pi * np.arange(m) / m
    d1 = x[:, 0, None] - src[0] * np.cos(ph)
    d2 = -src[0] * np.sin(ph)
    d3 = x[:, 1, None] - src[1]
    big = np.sqrt(d1**2 + d2**2 + d3**2)
    g = np.exp(1j * k * big) / (4 * np.pi * big)
    c = np.cos(n * ph) * (2 * np.pi / m)
    dg = g * (1j * k - 1 / big) / big * (nrm[:, 0, None] * d1 + nrm[:, 1, None] * d3)
    return (g * c).sum(axis=1), (dg * c).sum(axis=1)
