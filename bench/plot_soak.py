"""Plots orient_soak's RSS samples (--rss_csv) as docs/images/soak_rss.png.

    /usr/bin/python3 bench/plot_soak.py rss.csv docs/images/soak_rss.png "title"
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> None:
    src, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else "orientd RSS under load"
    t, rss = [], []
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["seconds"]) / 60.0)
            rss.append(int(row["rss_bytes"]) / 1048576.0)
    fig, ax = plt.subplots(figsize=(8, 3.2), dpi=100)
    ax.plot(t, rss, lw=1.2)
    ax.set_xlabel("minutes")
    ax.set_ylabel("orientd VmRSS (MiB)")
    ax.set_ylim(0, max(rss) * 1.5)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main()
