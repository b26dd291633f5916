"""The margins figure: one panel (group) per axis, one bar per law, the bracket drawn (docs/margins.md).

A bar runs from the axis's nominal value to the law's margin; the bracket (last pass, first fail) is an error bar
at its tip. A law with no margin found up to the axis's end has a hatched bar to the end and an arrow; a
non-monotone law, or one that fails at the nominal value, has no bar, only its label at the nominal value.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from pinsmc.plotting.style import pyplot, set_title

PANEL_SIZE = (3.4, 0.42)
"""[inches]: a panel's width, and its height per law (plus a fixed part for the axis labels)."""


def plot_margins(margins: Sequence[Mapping[str, Any]], title: str = "margins") -> Any:
    """The figure of ``margins``: ``Margin.as_dict()`` entries (law, axis, unit, verdict, margin, the bracket)."""
    plt = pyplot()
    axes_names = list(dict.fromkeys(m["axis"] for m in margins))
    laws = list(dict.fromkeys(m["law"] for m in margins))
    width, per_law = PANEL_SIZE
    fig, panels = plt.subplots(1, max(1, len(axes_names)), figsize=(width * max(1, len(axes_names)),
                                                                      1.3 + per_law * len(laws)),
                               squeeze=False, layout="constrained", sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, name in zip(panels[0], axes_names, strict=False):
        entries = {m["law"]: m for m in margins if m["axis"] == name}
        first = next(iter(entries.values()))
        nominal, end = first["nominal"], first["end"]
        for row, law in enumerate(laws):
            entry = entries.get(law)
            if entry is None:
                continue
            colour = colours[row % len(colours)]
            verdict = entry["verdict"]
            if verdict in ("margin", "no margin found"):
                tip = entry["margin"]
                ax.barh(row, tip - nominal, left=nominal, color=colour, alpha=0.8,
                        hatch="//" if verdict == "no margin found" else None, edgecolor="white")
                if entry["first_fail"] is not None:
                    low, high = sorted((entry["last_pass"], entry["first_fail"]))
                    ax.plot([low, high], [row, row], color="black", linewidth=1.2)
                    ax.plot([low, low], [row - 0.25, row + 0.25], color="black", linewidth=1.2)
                    ax.plot([high, high], [row - 0.25, row + 0.25], color="black", linewidth=1.2)
                else:
                    ax.annotate("", xy=(end, row), xytext=(end - 0.08 * (end - nominal), row),
                                arrowprops={"arrowstyle": "->", "color": "black"})
            else:
                ax.plot([nominal], [row], marker="x", color=colour, markersize=8)
                ax.text(nominal, row + 0.32, verdict, fontsize=7, ha="left" if end > nominal else "right")
        ax.axvline(nominal, color="0.3", linewidth=0.8)
        ax.set_xlim(nominal, end)  # the nominal on the left: a bar grows towards the end, whichever way it lies
        unit = first["unit"]
        ax.set_xlabel(f"{name} [{unit}]" if unit else name)
        ax.grid(axis="x", alpha=0.3)
    for ax in panels[0][len(axes_names):]:
        ax.set_visible(False)
    panels[0][0].set_yticks(range(len(laws)), laws)
    panels[0][0].invert_yaxis()
    set_title(fig, f"{title}: bar to the margin, bracket = (last pass, first fail); hatched: no margin up to the end")
    return fig
