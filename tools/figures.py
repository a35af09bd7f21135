"""tools/figures.py: the experiment figures, drawn with matplotlib (Debian's
python3-matplotlib, Agg: no display), for tools/experiments.

  line(tsv, name, ...)   a line plot of a figure's data (.tsv text)
  bar(tsv, name, ...)    a grouped bar chart of it
  sheet(paths, ...)      a contact sheet: PNGs in a grid, each captioned

Each returns the PNG's bytes; the caller writes them (and the .tsv beside
them). A figure is drawn from the text of its .tsv, so the picture shows
exactly the data kept beside it.

The .tsv: tab-separated, a header line naming the columns; the first column
is x (line: a number; bar: a category label), every other column a series,
except that "S:lo" and "S:hi" are the ends of series S's interval (drawn as
error bars). "nan", "-" or an empty cell is a missing value. Bad data raise
ValueError("NAME:LINE: what was wrong; what was expected").
"""
import io
import math

import matplotlib

matplotlib.use("Agg")
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
DPI = 100
SIZE = (900, 500)  # pixels, as the figures of docs/results have always been


def cell(s, name, lineno, col):
    if s in ("", "-", "nan"):
        return math.nan
    try:
        v = float(s)
    except ValueError:
        v = math.nan
        s = None
    if s is None or not math.isfinite(v):
        raise ValueError("%s:%d: cell of column %s is not a number; expected a number, "
                         "nan, - or nothing" % (name, lineno, col))
    return v


def read_tsv(text, name, numeric_x):
    """(header, x values or labels, {column: [values]}) of a figure's .tsv."""
    header, xs, cols = None, [], {}
    for lineno, line in enumerate(text.split("\n"), 1):
        if line == "" or line.startswith("#"):
            continue
        cells = line.split("\t")
        if header is None:
            if len(cells) < 2:
                raise ValueError("%s:%d: a header of x and at least one series expected"
                                 % (name, lineno))
            header = cells
            cols = {h: [] for h in header[1:]}
            continue
        if len(cells) != len(header):
            raise ValueError("%s:%d: %d cells; expected %d as in the header"
                             % (name, lineno, len(cells), len(header)))
        if numeric_x:
            x = cell(cells[0], name, lineno, header[0])
            if math.isnan(x):
                raise ValueError("%s:%d: x is missing; expected a number" % (name, lineno))
            xs.append(x)
        else:
            xs.append(cells[0])
        for h, c in zip(header[1:], cells[1:]):
            cols[h].append(cell(c, name, lineno, h))
    if header is None or not xs:
        raise ValueError("%s:1: no data rows; expected a header and at least one row" % name)
    for h in header[1:]:
        base, _, end = h.rpartition(":")
        if end in ("lo", "hi") and base not in cols:
            raise ValueError("%s:1: column %s has no series %s" % (name, h, base))
    return header, xs, cols


def series(header):
    """The series columns, in order: those that are not an interval's end."""
    return [h for h in header[1:] if h.rpartition(":")[2] not in ("lo", "hi") or
            h.rpartition(":")[0] not in header]


def png(fig):
    buf = io.BytesIO()
    FigureCanvasAgg(fig)
    # No Software/date metadata: the same data give the same bytes.
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def axes(title, xlabel, ylabel):
    fig = Figure(figsize=(SIZE[0] / DPI, SIZE[1] / DPI), dpi=DPI)
    # Room on the right for the legend, outside the data.
    ax = fig.add_axes([80 / SIZE[0], 70 / SIZE[1], 630 / SIZE[0], 380 / SIZE[1]])
    # Centred on the figure, not the axes, and smaller when long, so that a
    # long title (noise-transfer's) stays inside the picture.
    fig.text(0.5, 1 - 25 / SIZE[1], title, ha="center", va="center",
             fontsize=max(8.0, min(12.0, 1000.0 / max(1, len(title)))))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, color="0.88")
    ax.set_axisbelow(True)
    return fig, ax


def interval(cols, s, rows):
    """Series s's intervals as (rows that have one, centres, half-lengths),
    or None when it has none."""
    lo, hi = cols.get(s + ":lo"), cols.get(s + ":hi")
    if lo is None or hi is None:
        return None
    keep = [r for r in range(rows) if not (math.isnan(lo[r]) or math.isnan(hi[r]))]
    return keep, [(lo[r] + hi[r]) / 2 for r in keep], [(hi[r] - lo[r]) / 2 for r in keep]


def finish(fig, ax, header, cols, ymin, ymax):
    handles, labels = ax.get_legend_handles_labels()
    if any(s + ":lo" in cols for s in series(header)):
        handles.append(Line2D([], [], color="0.3", marker="|", linestyle="none", markersize=12))
        labels.append("bars: interval")
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    lo, hi = ax.get_ylim()
    lo = lo if ymin is None else ymin
    hi = hi if ymax is None else ymax
    ax.set_ylim(lo, hi if hi > lo else lo + 1)
    return png(fig)


def line(tsv, name, title, xlabel, ylabel, ymin=None, ymax=None):
    header, xs, cols = read_tsv(tsv, name, True)
    fig, ax = axes(title, xlabel, ylabel)
    names = series(header)
    span = (max(xs) - min(xs)) or 1.0
    for k, s in enumerate(names):
        c = "C%d" % (k % 10)
        ax.plot(xs, cols[s], color=c, linewidth=2, marker="o", markersize=5, label=s)
        iv = interval(cols, s, len(xs))
        if iv:
            # Side by side, so that the series' intervals do not hide each other.
            off = (k - (len(names) - 1) / 2.0) * 0.004 * span
            keep, mid, err = iv
            ax.errorbar([xs[r] + off for r in keep], mid, yerr=err, fmt="none",
                        ecolor=c, elinewidth=1.2, capsize=3, alpha=0.7)
    return finish(fig, ax, header, cols, ymin, ymax)


def bar(tsv, name, title, xlabel, ylabel, ymin=None, ymax=None):
    header, xs, cols = read_tsv(tsv, name, False)
    fig, ax = axes(title, xlabel, ylabel)
    names = series(header)
    w = 0.8 / len(names)
    for k, s in enumerate(names):
        c = "C%d" % (k % 10)
        pos = [r - 0.4 + (k + 0.5) * w for r in range(len(xs))]
        have = [r for r in range(len(xs)) if not math.isnan(cols[s][r])]
        ax.bar([pos[r] for r in have], [cols[s][r] for r in have], width=w * 0.97, color=c,
               label=s)
        iv = interval(cols, s, len(xs))
        if iv:
            keep, mid, err = iv
            ax.errorbar([pos[r] for r in keep], mid, yerr=err, fmt="none", ecolor="0.25",
                        elinewidth=1.2, capsize=3)
    ax.set_xticks(range(len(xs)), xs)
    ax.set_xlim(-0.5, len(xs) - 0.5)
    ax.grid(False, axis="x")
    return finish(fig, ax, header, cols, ymin, ymax)


PAD, CAPTION, TOP = 8, 18, 28  # pixels


def read_png(path):
    from matplotlib import image
    try:
        with open(path, "rb") as f:
            if f.read(8) != PNG_MAGIC:
                raise ValueError("not a PNG")
        return image.imread(path, format="png")
    except (OSError, ValueError, SyntaxError) as ex:
        raise ValueError("%s:0: cannot read as PNG (%s); expected a PNG image" % (path, ex))


def sheet(paths, title=None, labels=None, cols=3, scale=0.5):
    """A contact sheet: the images scaled by scale, cols per row in the order
    given, each under its label (else its file name), the title above."""
    if not paths or cols < 1 or not 0.05 <= scale <= 2.0:
        raise ValueError("sheet: at least one image, cols >= 1 and scale 0.05..2 expected")
    imgs = [read_png(p) for p in paths]
    cw = max(math.ceil(i.shape[1] * scale) for i in imgs)
    ch = max(math.ceil(i.shape[0] * scale) for i in imgs)
    c, rows = min(len(imgs), cols), (len(imgs) + cols - 1) // cols
    top = TOP if title else 0
    W, H = PAD + c * (cw + PAD), top + PAD + rows * (ch + CAPTION + PAD)
    fig = Figure(figsize=(W / DPI, H / DPI), dpi=DPI, facecolor="white")
    if title:
        fig.text(PAD / W, 1 - 20 / H, title, fontsize=12, fontweight="bold", va="center")
    for k, (img, p) in enumerate(zip(imgs, paths)):
        x = PAD + (k % cols) * (cw + PAD)
        y = top + PAD + (k // cols) * (ch + CAPTION + PAD)
        lab = labels[k] if labels and k < len(labels) else p.rsplit("/", 1)[-1]
        fig.text(x / W, 1 - (y + CAPTION / 2) / H, lab, fontsize=9, va="center")
        w, h = math.ceil(img.shape[1] * scale), math.ceil(img.shape[0] * scale)
        ax = fig.add_axes([x / W, 1 - (y + CAPTION + h) / H, w / W, h / H])
        ax.imshow(img, interpolation="antialiased")
        ax.set_axis_off()
    return png(fig)
