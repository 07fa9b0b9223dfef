"""HTML reports with matplotlib figures, written whole or not at all.

A report is one HTML file and a folder ``<name>_files/`` next to it holding its PNG images,
referred to by relative paths (the pair can be moved or zipped together). Everything is first
written under temporary names in the destination folder and then moved into place, so a failed
or cancelled run never leaves a half-written report under the requested name.

matplotlib draws with the Agg canvas directly (``FigureCanvasAgg`` on a ``Figure``), which is
the Agg backend without touching pyplot's global state: switching the global backend inside a
running QGIS would close figures that other plugins hold open.
"""

import html
import math
import numbers
import os
import shutil
import tempfile

#: Image resolution of the report figures (dots per inch).
FIGURE_DPI = 110

#: Colours of the simulated runs and of the field data in every plot.
FIELD_COLOUR = "black"


def _cell(value, float_format):
    """A table cell: a dash for a missing value (None, NaN), floats (numpy's too) formatted."""
    if value is None:
        return "&ndash;"
    if isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral):
        value = float(value)
        if math.isnan(value):
            return "&ndash;"
        return html.escape(float_format.format(value))
    return html.escape(str(value))


class HtmlReport:
    """Build a report section by section, then :meth:`write` it.

    Figures are given as callables ``draw(figure)`` that draw on a fresh matplotlib Figure;
    they run when the report is written.
    """

    def __init__(self, title):
        self.title = title
        self._blocks = []     # ("html", text) or ("figure", draw, caption, size)

    def heading(self, text, level=2):
        self._blocks.append(("html", "<h{0}>{1}</h{0}>".format(level, html.escape(text))))

    def paragraph(self, text):
        self._blocks.append(("html", "<p>{}</p>".format(html.escape(text))))

    def table(self, header, rows, caption=None, float_format="{:.4g}"):
        parts = ["<table>"]
        if caption:
            parts.append("<caption>{}</caption>".format(html.escape(caption)))
        parts.append("<tr>{}</tr>".format("".join(
            "<th>{}</th>".format(html.escape(str(h))) for h in header)))
        for row in rows:
            parts.append("<tr>{}</tr>".format("".join(
                "<td>{}</td>".format(_cell(v, float_format)) for v in row)))
        parts.append("</table>")
        self._blocks.append(("html", "\n".join(parts)))

    def figure(self, draw, caption, size=(7.0, 4.5)):
        self._blocks.append(("figure", draw, caption, size))

    def write(self, path):
        """Write the HTML file ``path`` and its images; returns the list of image paths.

        An existing report of that name (and its image folder) is replaced.
        """
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        path = os.path.abspath(path)
        folder = os.path.dirname(path)
        os.makedirs(folder, exist_ok=True)
        stem = os.path.splitext(os.path.basename(path))[0]
        files_name = stem + "_files"
        final_files = os.path.join(folder, files_name)
        tmp_files = tempfile.mkdtemp(prefix="." + files_name + ".", dir=folder)
        # mkdtemp/mkstemp create private entries; a report is meant to be shared and served.
        os.chmod(tmp_files, 0o755)
        tmp_html = None
        try:
            body = []
            names = []
            for block in self._blocks:
                if block[0] == "html":
                    body.append(block[1])
                    continue
                _kind, draw, caption, size = block
                name = "figure_{:02d}.png".format(len(names) + 1)
                fig = Figure(figsize=size)
                FigureCanvasAgg(fig)
                draw(fig)
                fig.tight_layout()
                fig.savefig(os.path.join(tmp_files, name), dpi=FIGURE_DPI)
                names.append(name)
                body.append('<figure><img src="{}/{}" alt="{}"><figcaption>{}</figcaption>'
                            '</figure>'.format(html.escape(files_name), name,
                                               html.escape(caption), html.escape(caption)))
            text = _PAGE.format(title=html.escape(self.title), body="\n".join(body))
            fd, tmp_html = tempfile.mkstemp(prefix="." + stem + ".", suffix=".html", dir=folder)
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                handle.write(text)
            os.chmod(tmp_html, 0o644)
            if os.path.isdir(final_files):
                shutil.rmtree(final_files)
            os.replace(tmp_files, final_files)
            tmp_files = None
            os.replace(tmp_html, path)
            tmp_html = None
        finally:
            if tmp_files is not None:
                shutil.rmtree(tmp_files, ignore_errors=True)
            if tmp_html is not None and os.path.exists(tmp_html):
                os.remove(tmp_html)
        return [os.path.join(final_files, n) for n in names]


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 60em; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
th, td {{ border: 1px solid #999; padding: 0.2em 0.6em; text-align: right; }}
th {{ background: #eee; }}
caption {{ text-align: left; font-style: italic; }}
figure {{ margin: 1em 0; }}
img {{ max-width: 100%; }}
</style>
</head>
<body>
<h1>{title}</h1>
{body}
</body>
</html>
"""


# ---------------------------------------------------------------------------------------------
# Plots of the calibration criteria. Each takes a Figure and the data (series keyed by label);
# the label "field" is drawn in FIELD_COLOUR so that field data stand out against the runs.

def _colour(label, index):
    return FIELD_COLOUR if label == "field" else "C{}".format(index % 10)


def plot_runout_histograms(fig, edges, series):
    """Runout histograms (share of blocks per bin, %) of each run and of the field data, as
    step lines on common bins (paper Fig. 10)."""
    ax = fig.add_subplot(1, 1, 1)
    for i, (label, counts) in enumerate(series.items()):
        total = float(sum(counts))
        share = [100.0 * c / total if total else 0.0 for c in counts]
        ax.stairs(share, edges, label=label, color=_colour(label, i),
                  linewidth=2.0 if label == "field" else 1.2)
    ax.set_xlabel("Runout (m)")
    ax.set_ylabel("Blocks (% of the run)")
    ax.legend()
    ax.grid(alpha=0.3)


def plot_volume_distributions(fig, series):
    """Cumulative number of blocks with volume >= V against V, log-log (paper Figs. 13, 15);
    ``series``: label -> (v, n_ge)."""
    ax = fig.add_subplot(1, 1, 1)
    for i, (label, (v, n)) in enumerate(series.items()):
        if len(v):
            # Markers keep a curve of one distinct volume visible.
            ax.plot(v, n, drawstyle="steps-post", marker="o", markersize=2.5, label=label,
                    color=_colour(label, i), linewidth=2.0 if label == "field" else 1.2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Block volume V (m3)")
    ax.set_ylabel("Number of blocks with volume >= V")
    ax.legend()
    ax.grid(alpha=0.3, which="both")


def plot_crossings(fig, labels, counts_above, volumes_above, volume_cut):
    """Blocks above the volume cut crossing the reference line (count and volume) per run and
    for the field data (paper Table 2)."""
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    colours = [_colour(label, i) for i, label in enumerate(labels)]
    pos = range(len(labels))
    ax1.bar(pos, counts_above, color=colours)
    ax2.bar(pos, volumes_above, color=colours)
    for ax in (ax1, ax2):
        ax.set_xticks(list(pos))
        ax.set_xticklabels(labels, rotation=45, ha="right")
        ax.grid(alpha=0.3, axis="y")
    ax1.set_ylabel("Crossing blocks > {:g} m3".format(volume_cut))
    ax2.set_ylabel("Crossing volume > {:g} m3 (m3)".format(volume_cut))


def plot_power_law_fits(fig, series):
    """Relative cumulative frequency against volume, log-log, with the fitted line of each
    group (paper Fig. 4); ``series``: label -> (v, p, fit)."""
    import numpy as np

    ax = fig.add_subplot(1, 1, 1)
    for i, (label, (v, p, fit)) in enumerate(series.items()):
        colour = "C{}".format(i % 10)
        ax.plot(v, p, "o", markersize=3, color=colour, alpha=0.6)
        if fit is not None:
            line_v = np.geomspace(fit.v_min, fit.v_max, 50)
            ax.plot(line_v, fit.predict(line_v), "-", color=colour,
                    label="{}: P = {:.4g} V^-{:.3g} (R2 {:.3f})".format(
                        label, fit.c, fit.b, fit.r2))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Fragment volume V (m3)")
    ax.set_ylabel("Relative cumulative frequency P (share >= V)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3, which="both")


def plot_deposit_map(fig, points, polygons, cogs, lines=(), release=None, max_points=20000):
    """Plan view of the deposits: stop points of each run (a sample of at most ``max_points``
    each), the outlines of their extent polygons, their centres of gravity, the reference line
    and the release centroid (paper Figs. 7, 9 and 14).

    ``points``: label -> (x, y); ``polygons``: label -> list of rings (K, 2) arrays;
    ``cogs``: label -> (x, y); ``lines``: vertex arrays; ``release``: (x, y) or None.
    """
    import numpy as np

    ax = fig.add_subplot(1, 1, 1)
    rng = np.random.default_rng(0)     # a fixed sample: the same report for the same data
    for i, (label, (x, y)) in enumerate(points.items()):
        colour = _colour(label, i)
        if len(x) > max_points:
            pick = rng.choice(len(x), max_points, replace=False)
            x, y = np.asarray(x)[pick], np.asarray(y)[pick]
        ax.plot(x, y, ".", markersize=1.5, color=colour, alpha=0.3)
        for ring in polygons.get(label, []):
            ax.plot(ring[:, 0], ring[:, 1], "-", color=colour, linewidth=1.0)
        if label in cogs:
            ax.plot(*cogs[label], marker="s" if label == "field" else "o", color=colour,
                    markeredgecolor="white", markersize=8, linestyle="none", label=label)
    for k, line in enumerate(lines):
        ax.plot(line[:, 0], line[:, 1], "-", color="grey", linewidth=2.0,
                label="reference line" if k == 0 else None)
    if release is not None:
        ax.plot(*release, marker="^", color="red", markersize=9, linestyle="none",
                label="release centroid")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
