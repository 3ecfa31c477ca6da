"""Study 1 of the paper (saloon, QVM against FVM, kerb and pothole at the rear right): the
numbers behind its findings and its Figs 4a, 4b, 5a, 5b.

Input: the contract channels of the runs, ``runs[(model, event)]``. The measures, all on
displacements from static equilibrium, time from the start of the run:

- peak and minimum of the unsprung (``wheel_z``) and sprung (``body_z``) displacement;
- 2 % settling time of the sprung response, from the start of the road input: the last time the
  response is outside a band of +-2 % of its amplitude about its final value, the amplitude
  being the change of level for a step (|y_end - y_0|) and the largest excursion for a transient
  that returns to level (the pothole);
- logarithmic decrement of the sprung response, delta = ln(a1 / a2) of the first two successive
  peaks of the same sign of y - y_end in the free response (after a step; after a transient input
  has ended) (Thomson, *Theory of Vibration*, sec. 2.6), and the equivalent damping ratio
  delta / sqrt(4 pi^2 + delta^2) it implies; with several modes in the response it is an
  apparent decrement, which is what the paper's "attenuation of successive peaks" describes;
- the largest difference between QVM and FVM rr, relative to the QVM's peak;
- for a pothole, the lowest sprung displacement while the input lasts (the road below level),
  relative to the depth.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Mapping

import numpy as np

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn: the plan reads this module
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

Channels = Mapping[str, np.ndarray]
STATION = "rr"
CORNER_NAMES = {"fr": "front right", "fl": "front left", "rl": "rear left", "rr": "rear right"}
SETTLING_BAND = 0.02


def _pyplot():
    """matplotlib's pyplot on the Agg backend, imported at the first figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def input_window(t: np.ndarray, road: np.ndarray, tol: float = 1e-9) -> tuple[float, float]:
    """First and last time the road input differs from its initial level by more than ``tol`` m
    (for a step, the end is the end of the run)."""
    off = np.flatnonzero(np.abs(road - road[0]) > tol)
    if len(off) == 0:
        return float(t[0]), float(t[0])
    last = off[-1] if abs(road[-1] - road[0]) <= tol else len(t) - 1
    return float(t[off[0]]), float(t[last])


def settling_time(t: np.ndarray, y: np.ndarray, start: float, step: bool) -> float:
    """2 % settling time (s) after ``start`` of a response to a step (``step``) or to a transient
    input (see the module docstring); NaN when the response is still outside the band in the
    last tenth of the run (the run is too short to tell)."""
    final = y[-1]
    amplitude = abs(final - y[0]) if step else float(np.abs(y - final).max())
    outside = np.flatnonzero(np.abs(y - final) > SETTLING_BAND * amplitude)
    if len(outside) == 0:
        return 0.0
    if t[outside[-1]] > t[0] + 0.9 * (t[-1] - t[0]):
        return math.nan
    return float(t[outside[-1] + 1] - start)


def successive_peaks(t: np.ndarray, y: np.ndarray, after: float) -> list[tuple[float, float]]:
    """(time, value) of the peak of each half-wave of y - y_end after ``after``, in order.

    A half-wave is a run of one sign; its peak is its largest excursion. Half-waves smaller
    than 0.1 % of the largest excursion (ripple of the wheel hop about a zero crossing) are
    merged into their neighbours, and a half-wave whose largest excursion is at its first sample
    (cut by ``after``: the rise of a step, or a response already under way) is not a peak.
    """
    keep = t > after
    tt, e = t[keep], (y - y[-1])[keep]
    floor = 1e-3 * np.abs(y - y[-1]).max()
    lobes: list[tuple[int, int]] = []  # (sign, [first, last] index) of each half-wave
    spans: list[list[int]] = []
    for i, v in enumerate(e):
        if abs(v) < floor:
            continue
        sgn = 1 if v > 0 else -1
        if lobes and lobes[-1][0] == sgn:
            spans[-1][1] = i
        else:
            lobes.append((sgn, i))
            spans.append([i, i])
    peaks = []
    for first, last in spans:
        k = first + int(np.argmax(np.abs(e[first : last + 1])))
        if k > first:
            peaks.append((float(tt[k]), float(e[k])))
    return peaks


def log_decrement(t: np.ndarray, y: np.ndarray, after: float) -> tuple[float, float]:
    """(delta, equivalent damping ratio) from the first two same-sign peaks after ``after``."""
    peaks = successive_peaks(t, y, after)
    same = [v for _, v in peaks if peaks and np.sign(v) == np.sign(peaks[0][1])]
    if len(same) < 2:
        return math.nan, math.nan
    delta = math.log(same[0] / same[1])
    return delta, delta / math.sqrt(4 * math.pi**2 + delta**2)


def response_measures(
    ch: Channels, station: str, start: float, end: float, step: bool
) -> dict[str, float]:
    """Peaks, settling and decrement at one station, in m and s; the decrement is of the free
    response, after the step or after a transient input has ended."""
    t = ch["time"]
    body, wheel = ch[f"{station}.body_z"], ch[f"{station}.wheel_z"]
    delta, zeta = log_decrement(t, body, start if step else end)
    return {
        "unsprung_peak_m": float(wheel.max()),
        "unsprung_min_m": float(wheel.min()),
        "sprung_peak_m": float(body.max()),
        "sprung_min_m": float(body.min()),
        "sprung_settling_2pct_s": settling_time(t, body, start, step),
        "sprung_log_decrement": delta,
        "sprung_damping_ratio": zeta,
    }


def event_measures(qvm: Channels, fvm: Channels, depth: float | None) -> dict:
    """All measures of one event: QVM, FVM at each corner, and their comparison at rr."""
    road = qvm[f"{STATION}.road_z"]
    start, end = input_window(qvm["time"], road)
    step = abs(road[-1] - road[0]) > 1e-9  # the road ends at another level
    out: dict = {
        "input_start_s": start,
        "input_end_s": end,
        "qvm": response_measures(qvm, STATION, start, end, step),
        "fvm": {c: response_measures(fvm, c, start, end, step) for c in CORNER_NAMES},
    }
    cmp = {}
    for part, key in (("unsprung", "wheel_z"), ("sprung", "body_z")):
        q, f = qvm[f"{STATION}.{key}"], fvm[f"{STATION}.{key}"]
        cmp[f"{part}_max_difference_rel"] = float(np.abs(q - f).max() / np.abs(q).max())
        cmp[f"{part}_peak_ratio_fvm_qvm"] = float(np.abs(f).max() / np.abs(q).max())
    q, f = out["qvm"], out["fvm"][STATION]
    cmp["settling_ratio_fvm_qvm"] = f["sprung_settling_2pct_s"] / q["sprung_settling_2pct_s"]
    out["qvm_vs_fvm_rr"] = cmp
    if depth is not None:
        during = (qvm["time"] >= start) & (qvm["time"] <= end)
        out["pothole"] = {
            "depth_m": depth,
            "duration_s": end - start,
            "qvm_sprung_descent_rel_depth": float(-qvm[f"{STATION}.body_z"][during].min() / depth),
            "fvm_rr_sprung_descent_rel_depth": float(
                -fvm[f"{STATION}.body_z"][during].min() / depth
            ),
            "qvm_unsprung_descent_rel_depth": float(
                -qvm[f"{STATION}.wheel_z"][during].min() / depth
            ),
            "qvm_tyre_force_min_n": float(qvm[f"{STATION}.tyre_force"].min()),
            "fvm_rr_tyre_force_min_n": float(fvm[f"{STATION}.tyre_force"].min()),
        }
    return out


def _axes(title: str, ylabel: str) -> tuple[Figure, Axes]:
    fig, ax = _pyplot().subplots(figsize=(7.0, 5.0), dpi=110)
    ax.set_title(title, fontsize=11)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.grid(True, lw=0.4, alpha=0.6)
    ax.axhline(0.0, color="0.5", lw=0.6)
    return fig, ax


def _note(ax: Axes, text: str) -> None:
    """The figure's key numbers, in a box under the axes (never over a curve)."""
    ax.figure.text(
        0.5,
        0.015,
        text,
        ha="center",
        va="bottom",
        fontsize=8,
        family="monospace",
        bbox=dict(boxstyle="round", fc="white", ec="0.7"),
    )


def unsprung_figure(qvm: Channels, fvm: Channels, m: dict, title: str, t_max: float) -> Figure:
    """Paper Fig. 4a / 5a: wheel displacement, QVM against the FVM's rear right, with the input."""
    fig, ax = _axes(title, "unsprung displacement (mm)")
    q, f, c = m["qvm"], m["fvm"][STATION], m["qvm_vs_fvm_rr"]
    _note(
        ax,
        f"peak / min (mm)  QVM {1e3 * q['unsprung_peak_m']:6.2f} / {1e3 * q['unsprung_min_m']:6.2f}\n"
        f"              FVM rr {1e3 * f['unsprung_peak_m']:6.2f} / {1e3 * f['unsprung_min_m']:6.2f}\n"
        f"largest difference {100 * c['unsprung_max_difference_rel']:.1f} % of the QVM peak",
    )
    t = qvm["time"]
    ax.plot(
        t,
        1e3 * qvm[f"{STATION}.road_z"],
        color="0.6",
        lw=1.0,
        ls=":",
        label="road input at the tyre",
    )
    ax.plot(
        fvm["time"],
        1e3 * fvm[f"{STATION}.wheel_z"],
        color="tab:blue",
        lw=1.6,
        label="FVM rear right",
    )
    ax.plot(t, 1e3 * qvm[f"{STATION}.wheel_z"], color="tab:red", lw=1.0, ls="--", label="QVM")
    ax.set_xlim(0.0, t_max)
    ax.legend(fontsize=9)
    fig.tight_layout(rect=(0.0, 0.13, 1.0, 1.0))
    return fig


def sprung_figure(qvm: Channels, fvm: Channels, m: dict, title: str, t_max: float) -> Figure:
    """Paper Fig. 4b / 5b: body displacement above each wheel of the FVM, and the QVM."""
    fig, ax = _axes(title, "sprung displacement (mm)")
    q, f = m["qvm"], m["fvm"][STATION]
    _note(
        ax,
        "            peak/min (mm)  2% settle  log dec\n"
        f"QVM     {1e3 * q['sprung_peak_m']:6.2f} / {1e3 * q['sprung_min_m']:6.2f}  "
        f"{q['sprung_settling_2pct_s']:6.2f} s  {q['sprung_log_decrement']:6.2f}\n"
        f"FVM rr  {1e3 * f['sprung_peak_m']:6.2f} / {1e3 * f['sprung_min_m']:6.2f}  "
        f"{f['sprung_settling_2pct_s']:6.2f} s  {f['sprung_log_decrement']:6.2f}",
    )
    colours = {"fr": "tab:green", "fl": "tab:orange", "rl": "tab:purple", "rr": "tab:blue"}
    for c, name in CORNER_NAMES.items():
        ax.plot(
            fvm["time"],
            1e3 * fvm[f"{c}.body_z"],
            color=colours[c],
            lw=1.6 if c == STATION else 1.0,
            label=f"FVM {name}",
        )
    ax.plot(
        qvm["time"], 1e3 * qvm[f"{STATION}.body_z"], color="tab:red", lw=1.2, ls="--", label="QVM"
    )
    ax.set_xlim(0.0, t_max)
    ax.legend(fontsize=9, ncol=2)
    fig.tight_layout(rect=(0.0, 0.13, 1.0, 1.0))
    return fig


FIGURES = {  # file stem -> (event, drawing, title, end of the time axis as in the paper, s)
    "fig4a": ("kerb", unsprung_figure, "Fig. 4a  Unsprung mass response to a 12 mm step", 2.0),
    "fig4b": ("kerb", sprung_figure, "Fig. 4b  Sprung mass response to a 12 mm step", 4.0),
    "fig5a": ("pothole", unsprung_figure, "Fig. 5a  Unsprung mass response to the pothole", 2.0),
    "fig5b": ("pothole", sprung_figure, "Fig. 5b  Sprung mass response to the pothole", 3.0),
    "fig5a-60mm": (
        "pothole-60mm",
        unsprung_figure,
        "Fig. 5a, pothole read as 60 mm long (0.06 s)",
        2.0,
    ),
    "fig5b-60mm": (
        "pothole-60mm",
        sprung_figure,
        "Fig. 5b, pothole read as 60 mm long (0.06 s)",
        3.0,
    ),
}
# the paper's events (the pothole at 10 m/s), and the pothole's two sensitivity readings at 1 m/s
EVENTS = ("kerb", "pothole", "pothole-60mm", "pothole-1mps")


def figures(
    runs: Mapping[tuple[str, str], Channels], measures: Mapping[str, dict]
) -> dict[str, Figure]:
    """The figures of study 1 by file stem, each with its key numbers (``event_measures``)."""
    return {
        stem: draw(runs[("qvm", event)], runs[("fvm", event)], measures[event], title, t_max)
        for stem, (event, draw, title, t_max) in FIGURES.items()
    }


def markdown_table(
    measures: Mapping[str, dict],
    descriptions: Mapping[str, str],
) -> str:
    """The study-1 table in Markdown (mm, s)."""
    rows = [
        ("unsprung peak (mm)", "unsprung_peak_m", 1e3),
        ("unsprung min (mm)", "unsprung_min_m", 1e3),
        ("sprung peak (mm)", "sprung_peak_m", 1e3),
        ("sprung min (mm)", "sprung_min_m", 1e3),
        ("sprung 2 % settling (s)", "sprung_settling_2pct_s", 1.0),
        ("sprung log decrement", "sprung_log_decrement", 1.0),
        ("sprung equivalent damping ratio", "sprung_damping_ratio", 1.0),
    ]
    lines = ["# Study 1: saloon, QVM against FVM, event at the rear right wheel", ""]
    for event, m in measures.items():
        lines += [
            f"## {event}: {descriptions[event]} (input from {m['input_start_s']:.3f} s to {m['input_end_s']:.3f} s)",
            "",
            "| measure | QVM | FVM rr | FVM rl | FVM fr | FVM fl |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for label, key, scale in rows:
            vals = [m["qvm"][key]] + [m["fvm"][c][key] for c in ("rr", "rl", "fr", "fl")]
            lines.append(f"| {label} | " + " | ".join(f"{scale * v:.3f}" for v in vals) + " |")
        c = m["qvm_vs_fvm_rr"]
        lines += [
            "",
            "| QVM against FVM rr | value |",
            "|---|---:|",
            f"| unsprung: largest difference / QVM peak | {100 * c['unsprung_max_difference_rel']:.1f} % |",
            f"| unsprung: FVM rr peak / QVM peak | {c['unsprung_peak_ratio_fvm_qvm']:.3f} |",
            f"| sprung: largest difference / QVM peak | {100 * c['sprung_max_difference_rel']:.1f} % |",
            f"| sprung: FVM rr peak / QVM peak | {c['sprung_peak_ratio_fvm_qvm']:.3f} |",
            f"| sprung: FVM rr settling / QVM settling | {c['settling_ratio_fvm_qvm']:.3f} |",
        ]
        if "pothole" in m:
            p = m["pothole"]
            lines += [
                f"| sprung descent while the input lasts ({p['duration_s']:.3f} s) / depth, QVM "
                f"| {p['qvm_sprung_descent_rel_depth']:.3f} |",
                f"| same, FVM rr | {p['fvm_rr_sprung_descent_rel_depth']:.3f} |",
                f"| lowest tyre force, QVM / FVM rr (N; negative: the linear tyre pulls) "
                f"| {p['qvm_tyre_force_min_n']:.0f} / {p['fvm_rr_tyre_force_min_n']:.0f} |",
            ]
        lines.append("")
    return "\n".join(lines) + "\n"
