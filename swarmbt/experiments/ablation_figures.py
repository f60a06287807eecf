"""The ablation figure (``ablation.png``): each addition's paired effect on whole-world success.

One panel per algorithm; a bar per addition, two bars where both exist: taking it out of the shipped
model (``shipped − X`` against shipped) and putting it into the literal set (``literal + X`` against
literal), each with its 95 % interval (:func:`swarmbt.experiments.ablation.paired_effect`). Written
by ``swarmbt report DB --plots DIR`` when the database holds the ablation sweep.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from swarmbt.errors import ResultsError

from .ablation import ALGORITHMS, AblationRow
from .figure_files import save_figure

__all__ = ["write_ablation_figure"]


def write_ablation_figure(rows: Sequence[AblationRow], out_dir: str | Path, *, dpi: int = 100) -> Path:
    """Write ``ablation.png`` into ``out_dir`` and return its path (needs the plot extra)."""
    from .figures import _matplotlib, plot_folder

    compared = [r for r in rows if r.effect is not None]
    if not compared:
        raise ResultsError("the ablation has no variant beside its base yet: nothing to plot")
    Figure, Canvas = _matplotlib()
    algorithms = [a for a in ALGORITHMS if any(r.variant.algorithm == a for r in compared)]
    additions = {a: sorted({r.variant.addition or "" for r in compared if r.variant.algorithm == a})
                 for a in algorithms}
    tallest = max(len(v) for v in additions.values())
    fig = Figure(figsize=(6.5, 1.2 + 0.32 * tallest * len(algorithms)), layout="constrained")
    Canvas(fig)
    axes = fig.subplots(len(algorithms), 1, squeeze=False,
                        height_ratios=[max(1, len(additions[a])) for a in algorithms])
    for ax, alg in zip(axes[:, 0], algorithms, strict=True):
        names = additions[alg]
        for kind, shift, colour, label in (("minus", -0.18, "tab:red", "shipped − X"),
                                           ("plus", 0.18, "tab:blue", "literal + X")):
            ys, xs, lo, hi = [], [], [], []
            for r in compared:
                if r.variant.algorithm == alg and r.variant.kind == kind and r.effect is not None:
                    y = names.index(r.variant.addition or "") + shift
                    ys.append(y)
                    xs.append(100 * r.effect.mean)
                    lo.append(100 * (r.effect.mean - r.effect.low))
                    hi.append(100 * (r.effect.high - r.effect.mean))
            if ys:
                ax.barh(ys, xs, height=0.34, color=colour, alpha=0.75, label=label,
                        xerr=[lo, hi], error_kw={"elinewidth": 0.8, "capsize": 2})
        ax.axvline(0.0, color="black", linewidth=0.6)
        ax.set_yticks(range(len(names)), names, fontsize=7)
        ax.invert_yaxis()
        ax.set_title(alg, fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
        ax.legend(fontsize=6, loc="lower right")
    axes[-1, 0].set_xlabel("paired effect on whole-world success (points, 95 % interval)", fontsize=8)
    path = plot_folder(out_dir) / "ablation.png"
    return save_figure(fig, path, dpi)
