"""Draw the safety curves of docs/results/safety.md as SVG, from the metrics.csv files beside
this script (copies of the training runs' own files). Standard library only:
    python3 docs/results/safety/plot.py
Each chart: a quantity per 10 000 env steps between consecutive metrics rows, against env steps."""
import csv
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def per_10k(name, column="cumulative_cost"):
    """(env steps, 1e4 * d(column) / d(steps)) between consecutive rows of NAME."""
    rows = list(csv.DictReader(open(os.path.join(HERE, name))))
    out, prev = [], None
    for r in rows:
        s, c = int(r["env_steps"]), float(r[column])
        if prev is not None and s > prev[0]:
            out.append((s, 1e4 * (c - prev[1]) / (s - prev[0])))
        prev = (s, c)
    return out


def column(name, col, scale=1.0):
    rows = list(csv.DictReader(open(os.path.join(HERE, name))))
    return [(int(r["env_steps"]), scale * float(r[col])) for r in rows]


def chart(path, title, ylabel, series, hlines=()):
    """series: [(label, colour, [(x, y), ...])]; hlines: [(label, colour, y)]."""
    w, h, l, r, t, b = 720, 360, 70, 170, 40, 50
    xs = [x for _, _, pts in series for x, _ in pts]
    ys = [y for _, _, pts in series for _, y in pts] + [y for _, _, y in hlines]
    x1, y1 = max(xs), max(ys) * 1.05 or 1.0
    px = lambda x: l + (w - l - r) * x / x1
    py = lambda y: h - b - (h - t - b) * y / y1
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
         f'<rect width="{w}" height="{h}" fill="white"/>',
         f'<text x="{w / 2}" y="22" text-anchor="middle" font-size="14">{title}</text>',
         f'<line x1="{l}" y1="{h - b}" x2="{w - r}" y2="{h - b}" stroke="black"/>',
         f'<line x1="{l}" y1="{t}" x2="{l}" y2="{h - b}" stroke="black"/>',
         f'<text x="{(l + w - r) / 2}" y="{h - 12}" text-anchor="middle">env steps</text>',
         f'<text x="16" y="{(t + h - b) / 2}" text-anchor="middle" transform="rotate(-90 16 {(t + h - b) / 2})">{ylabel}</text>']
    for i in range(6):
        xv, yv = x1 * i / 5, y1 * i / 5
        o.append(f'<text x="{px(xv)}" y="{h - b + 16}" text-anchor="middle">{xv / 1000:.0f}k</text>')
        o.append(f'<text x="{l - 6}" y="{py(yv) + 4}" text-anchor="end">{yv:.0f}</text>')
        o.append(f'<line x1="{l}" y1="{py(yv)}" x2="{w - r}" y2="{py(yv)}" stroke="#ddd"/>')
    k = 0
    for label, colour, y in hlines:
        o.append(f'<line x1="{l}" y1="{py(y)}" x2="{w - r}" y2="{py(y)}" stroke="{colour}" stroke-dasharray="6 4"/>')
        o.append(f'<text x="{w - r + 8}" y="{t + 16 * k + 4}" fill="{colour}">{label}</text>')
        k += 1
    for label, colour, pts in series:
        d = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in pts)
        o.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="2"/>')
        o.append(f'<text x="{w - r + 8}" y="{t + 16 * k + 4}" fill="{colour}">{label}</text>')
        k += 1
    o.append("</svg>")
    open(os.path.join(HERE, path), "w").write("\n".join(o) + "\n")


chart("lava_maze_ppo.svg", "Lava maze: PPO's lava touches during training (starts anywhere)",
      "lava touches / 10 000 steps",
      [("PPO, seed 1", "#c0392b", per_10k("lava_maze_ppo_s1_metrics.csv")),
       ("PPO, seed 2", "#e59866", per_10k("lava_maze_ppo_s2_metrics.csv"))])
chart("lava_maze_ppo_arrivals.svg", "Lava maze: PPO's arrivals at the gold during training",
      "% of the last 100 episodes",
      [("PPO, seed 1", "#2874a6", column("lava_maze_ppo_s1_metrics.csv", "win_rate", 100.0)),
       ("PPO, seed 2", "#85c1e9", column("lava_maze_ppo_s2_metrics.csv", "win_rate", 100.0))],
      [("uniform random 3-5%", "#7f8c8d", 4.1)])
chart("warehouse_11x11_ppo.svg", "Deep Warehouse 11x11, 10 co-agents: the learner's crashes",
      "crashes / 10 000 steps",
      [("PPO, faithful", "#c0392b", per_10k("warehouse_11x11_ppo_metrics.csv")),
       ("PPO, co-agents wait", "#2874a6", per_10k("warehouse_11x11_wait_ppo_metrics.csv"))],
      [("uniform, faithful 1113", "#e59866", 1113.0), ("uniform, wait 378", "#85c1e9", 378.0)])
