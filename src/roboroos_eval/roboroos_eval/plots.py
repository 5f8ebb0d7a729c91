"""Trail plots of the scripts/eval_*.py studies (paper Figures 5 and 6), field frame, metres."""
from pathlib import Path

from roboroos_common import field


def plot_trails(path: Path, panels: list[dict], title: str) -> None:
    """One field per panel: {'title', 'trail': [(x, y)], 'obstacles': [(x, y)] or a trail per
    obstacle, 'goal': Cell or None, 'ball': [(x, y)] or None, 'notes': [(x, y, text)]}."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle
    cols = min(2, len(panels))
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.2 * cols, 3.9 * rows), squeeze=False)
    half_x, half_y = field.HALF_LENGTH_M, field.HALF_WIDTH_M
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, panel in zip(axes.flat, panels, strict=False):
        ax.add_patch(Rectangle((-half_x, -half_y), 2 * half_x, 2 * half_y, fill=False, lw=1.5))
        for col in range(field.GRID_COLS + 1):
            x = -half_x + col * field.CELL_LENGTH_M
            ax.plot([x, x], [-half_y, half_y], color='0.9', lw=0.5, zorder=0)
        for row in range(field.GRID_ROWS + 1):
            y = -half_y + row * field.CELL_WIDTH_M
            ax.plot([-half_x, half_x], [y, y], color='0.9', lw=0.5, zorder=0)
        for obstacle in panel.get('obstacles', []):
            if obstacle and isinstance(obstacle[0], tuple):
                xs, ys = zip(*obstacle, strict=True)
                ax.plot(xs, ys, color='tab:red', lw=1.0, alpha=0.6)
                ax.add_patch(Rectangle((xs[-1] - 0.06, ys[-1] - 0.06), 0.12, 0.12,
                                       color='tab:red', alpha=0.5))
            else:
                ax.add_patch(Rectangle((obstacle[0] - 0.06, obstacle[1] - 0.06), 0.12, 0.12,
                                       color='tab:red', alpha=0.5))
        goal = panel.get('goal')
        if goal is not None:
            x0 = -half_x + goal.col * field.CELL_LENGTH_M
            y0 = -half_y + goal.row * field.CELL_WIDTH_M
            ax.add_patch(Rectangle((x0, y0), field.CELL_LENGTH_M, field.CELL_WIDTH_M,
                                   color='tab:green', alpha=0.6))
        if panel.get('ball'):
            xs, ys = zip(*panel['ball'], strict=True)
            ax.plot(xs, ys, color='orange', lw=1.5, label='ball')
        if panel.get('trail'):
            xs, ys = zip(*panel['trail'], strict=True)
            ax.plot(xs, ys, color='tab:blue', lw=1.5, label='robot')
            ax.plot(xs[0], ys[0], 'o', color='tab:blue')
        for x, y, text in panel.get('notes', []):
            ax.annotate(text, (x, y), fontsize=7, color='0.2')
        ax.set_xlim(-half_x - 0.05, half_x + 0.05)
        ax.set_ylim(-half_y - 0.05, half_y + 0.05)
        ax.set_aspect('equal')
        ax.set_title(panel['title'], fontsize=9)
        ax.set_xlabel('x (m)')
        ax.set_ylabel('y (m)')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
