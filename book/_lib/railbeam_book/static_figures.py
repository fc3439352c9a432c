"""Static explorers of chapters 4-6 and 11: railbeam precomputes a small grid, Plotly switches it.

The ipywidgets explorers of :mod:`railbeam_book.widgets` need a running kernel; in the HTML book
their controls would be dead. The explorers here work on the static page, offline: the curves
are computed at build time by railbeam for every combination of two parameters (5 x 5 settings
x 300 frequencies by default) and a slider per parameter picks the setting in the browser, with
plotly.js served from the book's own files (``make plotly`` copies it from the plotly pip
package into ``_static/plotly/``; the figure HTML loads it with a relative ``<script src>``, so
only pages with an explorer load it, and never from a CDN).

    from railbeam_book.static_figures import mobility_explorer
    mobility_explorer()            # in a notebook cell: the figure HTML (book pages only)

Each explorer is a :class:`StaticExplorer`: the parameter grid (:attr:`StaticExplorer.parameters`),
the abscissa, the traces and the precomputed values, ``values[i0, i1, trace, x]``. Its HTML
(:meth:`StaticExplorer.to_html`) holds the Plotly figure of the default setting with one slider
per parameter and a small script that, whenever a slider changes (``plotly_sliderchange``, or
``Plotly.relayout(gd, {"sliders[k].active": j})``), restyles every trace with the values of the
selected grid point. The page element carries ``data-explorer`` (the explorer's key) and
``data-parameters`` (names and grid values, JSON) so that a test can drive it.
"""

from __future__ import annotations

import html
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import product
from typing import Any

import numpy as np

import railbeam as rb
from railbeam.core.support import RAIL_LOSS_FACTOR
from railbeam.plotting import (
    COLOURS,
    WAVE_COLOURS,
    db,
    propagating_wavenumbers,
    wave_decay_rates,
)

__all__ = [
    "COLOURS",
    "PLOTLY_SRC",
    "Panel",
    "Parameter",
    "StaticExplorer",
    "Trace",
    "decay_explorer",
    "discrete_explorer",
    "dispersion_explorer",
    "grid_frequencies",
    "mobility_explorer",
]

#: plotly.js relative to a chapter page (book/NN_name.html -> _static/plotly/plotly.min.js)
PLOTLY_SRC = "../_static/plotly/plotly.min.js"
# COLOURS (colour-blind-safe, by name) and WAVE_COLOURS are railbeam.plotting's one palette
MN = 1e6
#: rail and pad loss factors of section 3 of the paper
ETA_PAD = 0.25
FONT_PX = 13  # about 9.75 pt: every text of the figure is at least this size
SIG_DIGITS = 5
X_DIGITS = 12  # the abscissa (frequencies) nearly exact: curves are steep near a cut-on
SLIDER_PX = 105  # height of one slider with its labels [CSS px]


def _log_ticks(x: np.ndarray) -> dict[str, Any]:
    """Ticks at 10, 20, 50, 100, ... written 10, 20, 50, 100, 200, 500, 1k, 2k, 5k, 10k."""
    vals = [m * 10.0**e for e in range(0, 6) for m in (1, 2, 5)]
    vals = [v for v in vals if x[0] * 0.999 <= v <= x[-1] * 1.001]
    text = [f"{v / 1000:g}k" if v >= 1000 else f"{v:g}" for v in vals]
    return {"tickmode": "array", "tickvals": vals, "ticktext": text}


def _log_y_ticks(log_range: tuple[float, float]) -> dict[str, Any]:
    """Ticks of a log y axis at 1, 2, 5 x 10^n (powers of ten only when it spans > 3 decades).

    All in the figure's font size (Plotly draws its own minor labels smaller).
    """
    lo, hi = log_range
    mantissas = (1.0,) if hi - lo > 3 else (1.0, 2.0, 5.0)
    vals = [m * 10.0**e for e in range(int(np.floor(lo)), int(np.ceil(hi)) + 1)
            for m in mantissas]
    vals = [v for v in vals if 10**lo <= v <= 10**hi]
    return {"tickmode": "array", "tickvals": vals, "ticktext": [f"{v:g}" for v in vals]}


def grid_frequencies(n: int = 300, f_min: float = 10.0, f_max: float = 10_000.0) -> np.ndarray:
    """``n`` log-spaced frequencies [Hz] of an explorer's grid.

    Args:
        n: number of frequencies (at least 2).
        f_min: range [Hz], 0 < f_min < f_max.
        f_max: range [Hz], 0 < f_min < f_max.

    Returns:
        (n,) array [Hz].

    Raises:
        ValueError: n < 2 or a bad range.
    """
    if int(n) != n or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    if not 0 < f_min < f_max:
        raise ValueError(f"need 0 < f_min < f_max, got {f_min!r}, {f_max!r}")
    return np.geomspace(f_min, f_max, int(n))


@dataclass(frozen=True)
class Parameter:
    """One control of a static explorer: a slider over ``values`` (in ``unit``)."""

    key: str
    label: str
    unit: str
    values: tuple[float, ...]
    default: float

    def __post_init__(self) -> None:
        """Check the fields; a bad value raises an error naming it."""
        if len(self.values) < 2:
            raise ValueError(f"parameter {self.key!r} needs at least two values")
        if self.default not in self.values:
            raise ValueError(f"default {self.default!r} of {self.key!r} is not one of "
                             f"{self.values}")

    @property
    def default_index(self) -> int:
        """Index of the default value in values."""
        return self.values.index(self.default)

    def step_label(self, v: float) -> str:
        """The slider label of value v."""
        return f"{v:g}"


@dataclass(frozen=True)
class Trace:
    """One curve: legend name, panel index (0-based), colour, dash style, legend entry."""

    name: str
    panel: int
    colour: str
    dash: str = "solid"
    width: float = 2.0
    show_legend: bool = True
    mode: str = "lines"


@dataclass(frozen=True)
class Panel:
    """One subplot: title and axes (log or linear)."""

    title: str
    x_label: str
    y_label: str
    x_log: bool = True
    y_log: bool = False
    y_range: tuple[float, float] | None = None


@dataclass
class StaticExplorer:
    """A precomputed two-parameter family of curves and its Plotly figure with sliders.

    Attributes:
        key: identifier (also the HTML element's ``data-explorer``).
        title: what the explorer shows (for the fallback text).
        parameters: the controls, one slider each.
        x: abscissa (frequency [Hz] or band centre [Hz]).
        traces, panels: what is drawn where.
        values: ``(len(p0.values), len(p1.values), ..., n_traces, n_x)`` (NaN: not drawn).
        height_px: figure height in CSS pixels.
        live_fallback: the running-notebook text points to a live explorer below (chapters
            4-6, 11-13); False: it names the function call whose arguments change the grid.
    """

    key: str
    title: str
    parameters: tuple[Parameter, ...]
    x: np.ndarray
    traces: tuple[Trace, ...]
    panels: tuple[Panel, ...]
    values: np.ndarray
    height_px: int = 640
    meta: dict[str, Any] = field(default_factory=dict)
    live_fallback: bool = True

    def __post_init__(self) -> None:
        """Check that values has the shape (parameters..., traces, x)."""
        shape = tuple(len(p.values) for p in self.parameters) + (len(self.traces), self.x.size)
        if self.values.shape != shape:
            raise ValueError(f"values have shape {self.values.shape}, expected {shape}")

    def index(self, **setting: float) -> tuple[int, ...]:
        """Grid indices of a setting (missing parameters at their default).

        Raises:
            ValueError: an unknown parameter or a value not on the grid.
        """
        known = {p.key for p in self.parameters}
        unknown = set(setting) - known
        if unknown:
            raise ValueError(f"unknown parameters {sorted(unknown)}; known: {sorted(known)}")
        idx = []
        for p in self.parameters:
            v = setting.get(p.key, p.default)
            if v not in p.values:
                raise ValueError(f"{p.key} = {v!r} is not on the grid {p.values}")
            idx.append(p.values.index(v))
        return tuple(idx)

    def curves(self, **setting: float) -> dict[str, np.ndarray]:
        """{trace name (panel-qualified): values} of one setting."""
        v = self.values[self.index(**setting)]
        return {f"{t.panel}:{t.name}": v[k] for k, t in enumerate(self.traces)}

    # --- Plotly ---------------------------------------------------------------------------
    def _axis_names(self, k: int) -> tuple[str, str]:
        return ("xaxis", "yaxis") if k == 0 else (f"xaxis{k + 1}", f"yaxis{k + 1}")

    def figure_json(self) -> dict[str, Any]:
        """The Plotly figure (data, layout) of the default setting.

        With one slider per parameter (method "skip": the page script restyles the traces).
        """
        n = len(self.panels)
        gap = 88 / self.height_px  # room for the x-axis title above and the panel title
        step = SLIDER_PX / self.height_px
        slider_space = step * len(self.parameters)
        top, bottom = 0.93, slider_space + 0.09
        h = (top - bottom - gap * (n - 1)) / n
        layout: dict[str, Any] = {
            "font": {"size": FONT_PX, "family": "Helvetica, Arial, sans-serif"},
            "margin": {"l": 62, "r": 12, "t": 36, "b": 36},
            "height": self.height_px, "autosize": True,
            "legend": {"orientation": "h", "x": 0, "y": 1.0, "yanchor": "bottom",
                       "font": {"size": FONT_PX}},
            "showlegend": True, "annotations": [], "paper_bgcolor": "white",
            "plot_bgcolor": "white", "hovermode": "closest",
        }
        for k, panel in enumerate(self.panels):
            xa, ya = self._axis_names(k)
            lo = top - k * (h + gap) - h
            ax_style = {"showline": True, "linecolor": "#444", "mirror": True,
                        "gridcolor": "#e5e5e5", "ticks": "outside",
                        "tickfont": {"size": FONT_PX}, "zeroline": False}
            layout[xa] = {**ax_style, "type": "log" if panel.x_log else "linear",
                          "domain": [0, 1], "anchor": ya.replace("axis", ""),
                          "title": {"text": panel.x_label, "font": {"size": FONT_PX},
                                    "standoff": 4},
                          "range": ([np.log10(self.x[0]), np.log10(self.x[-1])]
                                    if panel.x_log else [self.x[0], self.x[-1]]),
                          **(_log_ticks(self.x) if panel.x_log else {})}
            layout[ya] = {**ax_style, "type": "log" if panel.y_log else "linear",
                          "domain": [lo, lo + h], "anchor": xa.replace("axis", ""),
                          "title": {"text": panel.y_label, "font": {"size": FONT_PX}}}
            if panel.y_range is not None:
                layout[ya]["range"] = list(panel.y_range)
                layout[ya]["autorange"] = False
                if panel.y_log:
                    layout[ya].update(_log_y_ticks(panel.y_range))
            layout["annotations"].append({
                "text": panel.title, "xref": "paper", "yref": "paper", "x": 0,
                "y": lo + h, "xanchor": "left", "yanchor": "bottom", "showarrow": False,
                "font": {"size": FONT_PX}})
        sliders = []
        for j, p in enumerate(self.parameters):
            sliders.append({
                "active": p.default_index, "x": 0.0, "len": 1.0,
                "y": slider_space - step * j, "yanchor": "top", "xanchor": "left",
                "pad": {"t": 0, "b": 0}, "font": {"size": FONT_PX},
                "currentvalue": {"prefix": f"{p.label} = ", "suffix": f" {p.unit}".rstrip(),
                                 "font": {"size": FONT_PX}, "xanchor": "left"},
                "steps": [{"label": p.step_label(v), "method": "skip", "args": [],
                           "value": p.step_label(v)} for v in p.values],
                "name": p.key})
        layout["sliders"] = sliders
        default = self.values[tuple(p.default_index for p in self.parameters)]
        data = []
        for k, t in enumerate(self.traces):
            xa, ya = self._axis_names(t.panel)
            data.append({"type": "scatter", "mode": t.mode, "name": t.name,
                         "x": _rounded(self.x, X_DIGITS), "y": _rounded(default[k]),
                         "xaxis": xa.replace("axis", ""), "yaxis": ya.replace("axis", ""),
                         "line": {"color": t.colour, "dash": t.dash, "width": t.width},
                         "marker": {"color": t.colour, "size": 6},
                         "legendgroup": t.name, "showlegend": t.show_legend,
                         "connectgaps": False})
        return {"data": data, "layout": layout}

    def to_html(self, plotly_src: str = PLOTLY_SRC) -> str:
        """The figure as HTML.

        A div, a loader of plotly.js from ``plotly_src`` and the switching script.

        On a page of the HTML book (Sphinx marks its ``<html>`` with ``data-content_root``) the
        script loads plotly.js from the book's own files and draws the figure. Anywhere else, e.g.
        in JupyterLab, where the book's ``_static`` is not served, it requests nothing (no failed
        request, no console error) and the div keeps its one line, which points to the live
        explorer of the next cell; so does a notebook whose scripts are not run (untrusted).

        Args:
            plotly_src: URL of plotly.js relative to the page (default :data:`PLOTLY_SRC`).

        Returns:
            the HTML fragment (a ``div`` and one ``script``).
        """
        fig = self.figure_json()
        grid = np.moveaxis(self.values, -2, 0)  # (trace, *grid, x)
        payload = {"shape": [len(p.values) for p in self.parameters],
                   "y": [_rounded(g.reshape(-1, self.x.size)) for g in grid]}
        params = [{"key": p.key, "label": p.label, "unit": p.unit, "values": list(p.values)}
                  for p in self.parameters]
        div_id = f"railbeam-explorer-{self.key}"
        fallback = (f"{html.escape(self.title)}: the interactive figure of the HTML book. In a "
                    "running notebook the live explorer below does the same, for any value."
                    if self.live_fallback else
                    f"{html.escape(self.title)}: the interactive figure of the HTML book, "
                    "precomputed. In a running notebook, call the cell's function with other "
                    "values of its parameters.")
        return (
            f'<div class="railbeam-explorer" id="{div_id}" data-explorer="{self.key}" '
            f"data-parameters='{html.escape(json.dumps(params), quote=True)}' "
            f'data-plotly-src="{html.escape(plotly_src, quote=True)}" '
            'style="width:100%;max-width:100%">'
            f"<p><em>{fallback}</em></p></div>\n"
            "<script>\n(function () {\n"
            f'  var el = document.getElementById("{div_id}");\n'
            '  var book = document.documentElement.hasAttribute("data-content_root");\n'
            "  if (!el || (!window.Plotly && !book)) { return; }\n"
            f'  el.style.minHeight = "{self.height_px}px";\n'
            f"  var fig = {_json(fig)};\n"
            f"  var grid = {_json(payload)};\n"
            "  function start() {\n" + _SWITCH_JS + "  }\n" + _LOAD_JS + "\n})();\n</script>\n")

    def _repr_html_(self) -> str:
        return self.to_html()


# plotly.js once per page (a page may hold several explorers), then start() of each explorer;
# if it cannot be loaded, the explorer's one line stays and its height is released.
_LOAD_JS = """
  if (window.Plotly) { start(); return; }
  var src = el.getAttribute("data-plotly-src");
  if (!window.railbeamPlotly) {
    window.railbeamPlotly = new Promise(function (resolve, reject) {
      var s = document.createElement("script");
      s.src = src;
      s.onload = resolve;
      s.onerror = reject;
      document.head.appendChild(s);
    });
  }
  window.railbeamPlotly.then(start, function () { el.style.minHeight = ""; });"""

# The page script: find the grid point of the sliders' active steps, restyle every trace.
_SWITCH_JS = """
  el.innerHTML = "";
  var traces = fig.data.map(function (_, k) { return k; });
  function flat() {
    var s = el.layout.sliders, i = 0;
    for (var j = 0; j < grid.shape.length; j++) { i = i * grid.shape[j] + s[j].active; }
    return i;
  }
  var shown = -1;
  function show() {
    var i = flat();
    if (i === shown) { return; }
    shown = i;
    Plotly.restyle(el, {y: grid.y.map(function (t) { return t[i]; })}, traces);
    el.setAttribute("data-setting", String(i));
  }
  Plotly.newPlot(el, fig.data, fig.layout, {responsive: true, displaylogo: false,
                 modeBarButtonsToRemove: ["select2d", "lasso2d"]}).then(function () {
    shown = flat();
    el.setAttribute("data-setting", String(shown));
    el.on("plotly_sliderchange", function () { setTimeout(show, 0); });
    el.on("plotly_relayout", function () { show(); });
    el.setAttribute("data-ready", "1");
  });
"""


def _rounded(a: np.ndarray, digits: int = SIG_DIGITS) -> Any:
    """Values rounded to ``digits`` significant digits, NaN/inf as None (JSON null)."""
    a = np.asarray(a, dtype=float)
    out = np.full(a.shape, np.nan)
    ok = np.isfinite(a)
    if np.any(ok):
        v = a[ok]
        mag = np.where(v == 0, 0, np.floor(np.log10(np.abs(np.where(v == 0, 1, v)))))
        scale = 10.0 ** (digits - 1 - mag)
        out[ok] = np.round(v * scale) / scale
    return [None if not np.isfinite(x) else float(x) for x in out.ravel()] if a.ndim == 1 \
        else [_rounded(row, digits) for row in out]


def _json(obj: Any) -> str:
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def _grid(parameters: Sequence[Parameter], n_traces: int, n_x: int,
          compute: Callable[..., np.ndarray]) -> np.ndarray:
    """values[i0, i1, ..., trace, x] = compute(**setting)."""
    shape = tuple(len(p.values) for p in parameters)
    out = np.full(shape + (n_traces, n_x), np.nan)
    for idx in product(*(range(s) for s in shape)):
        setting = {p.key: p.values[i] for p, i in zip(parameters, idx, strict=True)}
        out[idx] = compute(**setting)
    return out


def _support(k_y: float | None = None, k_z: float | None = None,
             spacing: float | None = None) -> rb.PadSupport:
    sup = rb.load_support()
    changes: dict[str, float] = {}
    if k_y is not None:
        changes["k_y"] = k_y * MN
    if k_z is not None:
        changes["k_z"] = k_z * MN
    if spacing is not None:
        changes["sleeper_spacing"] = spacing
    return sup.replace(**changes) if changes else sup


K_Y_VALUES = (60.0, 90.0, 120.0, 200.0, 400.0)   # MN/m, Table 2: 120
K_Z_VALUES = (15.0, 25.0, 40.0, 60.0, 100.0)     # MN/m, Table 2: 40
RAIL_LOSS_FACTOR_VALUES = (0.005, 0.01, 0.02, 0.05, 0.1)  # section 3: 0.02
DISPERSION_WAVES = ("i", "iii", "Ve", "I", "II")


def _pad_stiffness_parameters(k_y_mn: Sequence[float], k_z_mn: Sequence[float],
                              base: rb.PadSupport) -> tuple[Parameter, Parameter]:
    """The two sliders of the chapter 4 and 5 explorers.

    Pad k_y and k_z [MN/m per pad], with Table 2's values as the defaults.
    """
    return (Parameter("k_y", "pad k<sub>y</sub>", "MN/m", tuple(float(v) for v in k_y_mn),
                      base.k_y / MN),
            Parameter("k_z", "pad k<sub>z</sub>", "MN/m", tuple(float(v) for v in k_z_mn),
                      base.k_z / MN))


def dispersion_explorer(k_y_mn: Sequence[float] = K_Y_VALUES,
                        k_z_mn: Sequence[float] = K_Z_VALUES, n_freq: int = 600,
                        rail_loss_factor: float = RAIL_LOSS_FACTOR) -> StaticExplorer:
    """Chapter 4.

    Dispersion curves of the undamped supported rail (|Re xi| where the wave propagates, paper
    Fig. 4 b) and the decay rate of each wave with damping (eq. 34, Fig. 9), over a grid of pad
    stiffnesses k_y (vertical) x k_z (lateral), per pad [MN/m].

    Args:
        k_y_mn: grid values [MN/m]; each must contain Table 2's value (120, 40).
        k_z_mn: grid values [MN/m]; each must contain Table 2's value (120, 40).
        n_freq: log-spaced frequencies, 10 Hz - 10 kHz.
        rail_loss_factor: eta_r of the damped track (the pads keep Table 2's eta_p).

    Returns:
        a :class:`StaticExplorer` with traces "i", "iii", "Ve/iv", "I", "II" in panel 0
        (wavenumber [rad/m]) and panel 1 (decay rate [dB/m]).
    """
    f = grid_frequencies(n_freq)
    sec = rb.load_section()
    base = rb.load_support()
    params = _pad_stiffness_parameters(k_y_mn, k_z_mn, base)
    names = {"Ve": "Ve/iv"}
    traces = tuple(Trace(names.get(lab, lab), panel, WAVE_COLOURS[lab],
                         show_legend=panel == 0)
                   for panel in (0, 1) for lab in DISPERSION_WAVES)

    def compute(k_y: float, k_z: float) -> np.ndarray:
        sup = _support(k_y, k_z)
        prop = propagating_wavenumbers(rb.BeamModel(sec, sup.undamped()).waves(f))
        decay = wave_decay_rates(rb.BeamModel(sec, sup, rail_loss_factor=rail_loss_factor)
                                 .waves(f))
        nan = np.full(f.size, np.nan)
        rows = [prop.get(lab, nan) for lab in DISPERSION_WAVES]
        rows += [decay.get(lab, nan) for lab in DISPERSION_WAVES]
        return np.array(rows)

    panels = (Panel("(a) dispersion, undamped support", "Frequency [Hz]",
                    "Wavenumber [rad/m]", y_log=True, y_range=(-2.5, 1.7)),
              Panel("(b) decay rate per wave, eq. (34)", "Frequency [Hz]",
                    "Decay rate [dB/m]", y_log=True, y_range=(-2.0, 2.3)))
    return StaticExplorer("dispersion", "Dispersion explorer", params, f, traces, panels,
                          _grid(params, len(traces), f.size, compute), height_px=780,
                          meta={"rail_loss_factor": rail_loss_factor})


def mobility_explorer(k_y_mn: Sequence[float] = K_Y_VALUES,
                      k_z_mn: Sequence[float] = K_Z_VALUES, n_freq: int = 600,
                      rail_loss_factor: float = RAIL_LOSS_FACTOR) -> StaticExplorer:
    """Chapter 5.

    Point and cross mobilities of the beam model beside the Timoshenko beams (paper Figs. 6 a, b
    and 8 b) over a grid of pad stiffnesses k_y x k_z [MN/m per pad].

    Panels: (a) vertical point mobility at position 1, (b) lateral at position 2, (c) cross
    mobility, lateral at position 2 per vertical force at position 4, with eq. (33) at its
    best-fit X_dB (:func:`railbeam.fit_x_db`). Values in dB re 1 m/s/N.

    Returns:
        a :class:`StaticExplorer` with traces "beam model", "Timoshenko" (panels 0, 1) and
        "beam model", "eq. (33), best-fit X<sub>dB</sub>" (panel 2).
    """
    f = grid_frequencies(n_freq)
    sec = rb.load_section()
    base = rb.load_support()
    params = _pad_stiffness_parameters(k_y_mn, k_z_mn, base)
    beam_c, timo_c = COLOURS["black"], COLOURS["vermillion"]
    traces = (Trace("beam model", 0, beam_c), Trace("Timoshenko", 0, timo_c, "dash"),
              Trace("beam model", 1, beam_c, show_legend=False),
              Trace("Timoshenko", 1, timo_c, "dash", show_legend=False),
              Trace("beam model", 2, beam_c, show_legend=False),
              Trace("eq. (33), best-fit X<sub>dB</sub>", 2, COLOURS["blue"], "dot", 2.5))
    iw = 2j * np.pi * f

    def compute(k_y: float, k_z: float) -> np.ndarray:
        sup = _support(k_y, k_z)
        beam = rb.BeamModel(sec, sup, rail_loss_factor=rail_loss_factor)
        ws = beam.waves(f)
        rv = rb.TimoshenkoModel(sec, sup, "vertical", rail_loss_factor).receptance(
            f, 1, "vertical")
        rl = rb.TimoshenkoModel(sec, sup, "lateral", rail_loss_factor).receptance(
            f, 2, "lateral")
        cross = beam.receptance(f, 4, "vertical", 2, "lateral", waves=ws)
        x_db = rb.fit_x_db(f, cross, rv, rl).x_db
        return np.array([db(beam.mobility(f, 1, "vertical", waves=ws)), db(iw * rv),
                         db(beam.mobility(f, 2, "lateral", waves=ws)), db(iw * rl),
                         db(iw * cross), db(iw * rb.twins_cross_receptance(rv, rl, x_db))])

    unit = "Mobility [dB re 1 m/s/N]"
    panels = (Panel("(a) vertical, position 1", "Frequency [Hz]", unit, y_range=(-160, -80)),
              Panel("(b) lateral, position 2", "Frequency [Hz]", unit, y_range=(-160, -70)),
              Panel("(c) cross: vertical force at 4, lateral response at 2", "Frequency [Hz]",
                    unit, y_range=(-180, -90)))
    return StaticExplorer("mobility", "Mobility explorer", params, f, traces, panels,
                          _grid(params, len(traces), f.size, compute), height_px=900,
                          meta={"rail_loss_factor": rail_loss_factor})


def decay_explorer(k_z_mn: Sequence[float] = K_Z_VALUES,
                   rail_loss_factor: Sequence[float] = RAIL_LOSS_FACTOR_VALUES, f_min: float = 50.0,
                   f_max: float = 10_000.0, method: str = "points") -> StaticExplorer:
    """Chapter 6.

    Track decay rates (eq. 35, EN 15461 positions) of the beam model and the Timoshenko beams
    (paper Fig. 10) over a grid of the lateral pad stiffness k_z [MN/m per pad] x the rail loss
    factor eta_r, in one-third octave bands.

    Panels: (a) vertical force and response at position 4, (b) lateral at position 2.

    Returns:
        a :class:`StaticExplorer` with traces "beam model", "Timoshenko" in both panels
        (decay rate [dB/m] per band centre).
    """
    bands = rb.third_octave_bands(f_min, f_max)
    sec = rb.load_section()
    base = rb.load_support()
    params = (Parameter("k_z", "pad k<sub>z</sub>", "MN/m", tuple(float(v) for v in k_z_mn),
                        base.k_z / MN),
              Parameter("rail_loss_factor", "rail loss factor η<sub>r</sub>", "",
                        tuple(float(v) for v in rail_loss_factor), RAIL_LOSS_FACTOR))
    beam_c, timo_c = COLOURS["black"], COLOURS["vermillion"]
    traces = (Trace("beam model", 0, beam_c, mode="lines+markers"),
              Trace("Timoshenko", 0, timo_c, "dash", mode="lines+markers"),
              Trace("beam model", 1, beam_c, show_legend=False, mode="lines+markers"),
              Trace("Timoshenko", 1, timo_c, "dash", show_legend=False,
                    mode="lines+markers"))

    def compute(k_z: float, rail_loss_factor: float) -> np.ndarray:
        sup = _support(k_z=k_z)
        beam = rb.BeamModel(sec, sup, rail_loss_factor=rail_loss_factor)
        tv = rb.TimoshenkoModel(sec, sup, "vertical", rail_loss_factor)
        tl = rb.TimoshenkoModel(sec, sup, "lateral", rail_loss_factor)
        return np.array([rb.track_decay_rate(beam, bands, 4, "vertical", method=method),
                         rb.track_decay_rate(tv, bands, 1, "vertical", method=method),
                         rb.track_decay_rate(beam, bands, 2, "lateral", method=method),
                         rb.track_decay_rate(tl, bands, 2, "lateral", method=method)])

    panels = (Panel("(a) vertical, position 4", "Band centre frequency [Hz]",
                    "Decay rate [dB/m]", y_log=True, y_range=(-1.0, 1.5)),
              Panel("(b) lateral, position 2", "Band centre frequency [Hz]",
                    "Decay rate [dB/m]", y_log=True, y_range=(-1.0, 1.5)))
    return StaticExplorer("decay", "Decay-rate explorer", params, bands.nominal_hz, traces,
                          panels, _grid(params, len(traces), bands.nominal_hz.size, compute),
                          height_px=780, meta={"method": method})


SPACING_VALUES = (0.5, 0.55, 0.6, 0.65, 0.7)      # m, Table 2: 0.60
K_Y_DISCRETE_VALUES = (60.0, 90.0, 120.0, 180.0, 300.0)  # MN/m per pad, Table 2: 120


def discrete_explorer(spacing_m: Sequence[float] = SPACING_VALUES,
                      k_y_mn: Sequence[float] = K_Y_DISCRETE_VALUES, n_freq: int = 1000,
                      f_min: float = 100.0, f_max: float = 3000.0,
                      rail_loss_factor: float = RAIL_LOSS_FACTOR) -> StaticExplorer:
    """Chapter 11.

    Vertical point mobility (position 1) of the 7-DOF beam on discrete supports
    (:class:`railbeam.core.periodic.DiscreteTrack`) with the force at mid-span and above a
    sleeper, beside the paper's smeared support (pad / spacing, eq. 8), over a grid of the
    sleeper spacing L [m] x the vertical pad stiffness k_y [MN/m per pad]. The pinned-pinned
    peak at mid-span moves with the spacing roughly as 1/L^2.

    Panels: (a) the three mobilities [dB re 1 m/s/N], (b) mid-span minus above a sleeper [dB].

    Args:
        spacing_m: sleeper spacings [m]; must contain Table 2's 0.60.
        k_y_mn: vertical pad stiffnesses per pad [MN/m]; must contain Table 2's 120.
        n_freq: log-spaced frequencies from ``f_min`` to ``f_max`` [Hz]; the default 1000 keeps
            the sharp pinned-pinned peak within about 0.5 dB of a converged curve.
        f_min: lowest frequency [Hz].
        f_max: highest frequency [Hz].
        rail_loss_factor: eta_r (the pads keep Table 2's loss factor).

    Returns:
        a :class:`StaticExplorer` with traces "mid-span", "above a sleeper", "smeared (paper)"
        in panel 0 and "mid-span − above a sleeper" in panel 1.

    Raises:
        ValueError: a grid without Table 2's values, or a bad frequency range.
    """
    from railbeam.core.periodic import DiscreteTrack

    f = grid_frequencies(n_freq, f_min, f_max)
    sec = rb.load_section()
    base = rb.load_support()
    params = (Parameter("spacing", "sleeper spacing L", "m",
                        tuple(float(v) for v in spacing_m), base.sleeper_spacing),
              Parameter("k_y", "pad k<sub>y</sub>", "MN/m", tuple(float(v) for v in k_y_mn),
                        base.k_y / MN))
    traces = (Trace("mid-span", 0, COLOURS["black"]),
              Trace("above a sleeper", 0, COLOURS["blue"], "dash"),
              Trace("smeared (paper)", 0, COLOURS["vermillion"], "dot", 2.5),
              Trace("mid-span − above a sleeper", 1, COLOURS["green"]))

    def compute(spacing: float, k_y: float) -> np.ndarray:
        model = rb.BeamModel(sec, _support(k_y=k_y, spacing=spacing),
                             rail_loss_factor=rail_loss_factor)
        track = DiscreteTrack(model)
        sol = track.solve(f)
        mid = track.mobility(f, 1, "vertical", force_at="midspan", solution=sol)
        slp = track.mobility(f, 1, "vertical", force_at="sleeper", solution=sol)
        return np.array([db(mid), db(slp), db(model.mobility(f, 1, "vertical")),
                         db(mid) - db(slp)])

    unit = "Mobility [dB re 1 m/s/N]"
    panels = (Panel("(a) vertical point mobility, position 1", "Frequency [Hz]", unit,
                    y_range=(-130, -80)),
              Panel("(b) mid-span minus above a sleeper", "Frequency [Hz]", "Difference [dB]",
                    y_range=(-10, 30)))
    return StaticExplorer("discrete", "Discrete-support explorer", params, f, traces, panels,
                          _grid(params, len(traces), f.size, compute), height_px=780,
                          meta={"rail_loss_factor": rail_loss_factor})
