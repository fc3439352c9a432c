"""Rolling noise on the 7-DOF rail.

Roughness, wheel-rail interaction, radiation (TWINS-type chain, simplified; every formula cited in
its module).

Modules: :mod:`~railbeam.noise.excitation` (roughness, contact filter, eqs. N1-N2),
:mod:`~railbeam.noise.interaction` (contact, wheel, rail receptances, eqs. N3-N6),
:mod:`~railbeam.noise.wheel` (the modal wheel and its radiation, eqs. W1-W4),
:mod:`~railbeam.noise.radiation` (decay integral, radiation efficiencies, A-weighting, N7-N12),
:mod:`~railbeam.noise.bem2d` (a 2D boundary-element solver of the exterior Helmholtz problem,
eqs. B1-B2) and :mod:`~railbeam.noise.rail_radiation` (the rail's sigma_v, sigma_l and radiated
power per metre from its outline, free and above a reflecting plane, eqs. R1-R3;
``Radiators(rail_model="bem")`` uses them), :mod:`~railbeam.noise.rail_directivity` (its
far-field pattern in the cross-section from the BEM solution, eqs. D1-D3, the 60E1 cache),
:mod:`~railbeam.noise.chain` (the chain per band, vectorised over pass-bys),
:mod:`~railbeam.noise.trial` (the Niederwangen pass-by data: measured damper effects) and
:mod:`~railbeam.noise.effects` (predicted damper effects, variants "model" and "hybrid"),
:mod:`~railbeam.noise.cnossos` (the CNOSSOS-EU railway tables: transfer functions, contact
filter, roughness; ``Contact(wheel="cnossos")`` radiates its 920 mm wheel) and
:mod:`~railbeam.noise.cnossos_compare` (the chain against those tables);
:mod:`~railbeam.noise.contact` (the Hertzian contact ellipse and its filters, eqs. E1-E7) with
its independent grid solution :mod:`~railbeam.noise.hertz_reference`,
:mod:`~railbeam.noise.wheel_modes` (a wheel by its per-mode arrays, eq. M1),
:mod:`~railbeam.noise.interaction2` (the coupled vertical-lateral contact, eqs. I1-I4),
:mod:`~railbeam.noise.coupled_chain` (that contact in band form) and
:mod:`~railbeam.noise.wheel_radiation` (the wheel's power from its modes, eqs. R1-R3).
:mod:`~railbeam.noise.passby` (the pass-by at a microphone: every wheel, decaying rail lines,
sleepers, directivities, ground, exposure over an interval),
:mod:`~railbeam.noise.passby_directivity` (its tabulated directivities: the rail's from the BEM,
the wheel's about the axle per mode family), :mod:`~railbeam.noise.train` (the
trial's axles, speeds, intervals and site) and :mod:`~railbeam.noise.passby_trial` (every
pass-by and section at its microphone).
"""

from railbeam.noise.chain import (
    COMPONENTS,
    NoisePrediction,
    Radiators,
    TrackNoiseResponse,
    check_roughness_coverage,
    predict,
    track_response,
)
from railbeam.noise.excitation import (
    DEFAULT_WHEEL_ROUGHNESS_DB,
    RoughnessSpectrum,
    contact_filter,
    load_rail_roughness,
    read_roughness_file,
)
from railbeam.noise.interaction import Contact, interaction, rail_receptances
from railbeam.noise.radiation import a_weighting_db, cylinder_efficiency, piston_efficiency
from railbeam.noise.rail_radiation import (
    RailRadiation,
    rail_radiated_power_per_m,
    rail_radiation,
    rail_radiation_efficiency,
)
from railbeam.noise.wheel import ModalWheel, ring_efficiency

__all__ = ["COMPONENTS", "Contact", "DEFAULT_WHEEL_ROUGHNESS_DB", "ModalWheel",
           "NoisePrediction", "Radiators", "RailRadiation", "RoughnessSpectrum",
           "TrackNoiseResponse", "a_weighting_db", "check_roughness_coverage", "contact_filter",
           "cylinder_efficiency", "interaction", "load_rail_roughness", "piston_efficiency",
           "predict", "rail_radiated_power_per_m", "rail_radiation", "rail_radiation_efficiency",
           "rail_receptances", "read_roughness_file", "ring_efficiency", "track_response"]
