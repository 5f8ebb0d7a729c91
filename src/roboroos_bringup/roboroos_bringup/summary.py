"""The match summary as the Markdown table a person reads after the match."""
from roboroos_bringup.match_metrics import MatchSummary


def format_table(summary: MatchSummary) -> str:
    """The summary as a Markdown table a person reads after the match."""
    rows = [('final score (ours : theirs)', f'{summary.score_ours} : {summary.score_theirs}'),
            ('goals', '; '.join(summary.goals) or 'none'),
            ('shots (kicks started)', summary.shots),
            ('kick direction error median / p95 (deg)',
             _fmt(summary.kick_error_deg_median) + ' / ' + _fmt(summary.kick_error_deg_p95)),
            ('kicks at the hit: measured, median / p95 error (deg), contested; missed, pinned; '
             'keeper clears',
             f'{summary.kicks_hit}, {_fmt(summary.kick_hit_error_deg_median)} / '
             f'{_fmt(summary.kick_hit_error_deg_p95)}, {summary.kicks_contested}; '
             f'{summary.kicks_missed}, {summary.kicks_pinned}; {summary.keeper_clears}'),
            ('robot contacts (footprints within 4 mm): all / with opponents',
             f'{summary.robot_contacts} / {summary.collisions_with_opponents}'),
            ('contacts ours drove into: all / above 0.5 m/s',
             f'{summary.contacts_caused_by_ours} / {summary.hard_contacts_caused_by_ours}'),
            ('contacts ours drove into above 0.5 m/s, each', '; '.join(summary.hard_contacts)
             or 'none'),
            ('own goals', summary.own_goals),
            ('ball path length (m)', f'{summary.ball_path_m:.2f}'),
            ('packets transmitted', summary.packets_transmitted),
            ('packet loss per robot', ', '.join(f'{k} {v:.1%}' for k, v in
                                                sorted(summary.packet_loss_ratio.items()))),
            ('frame age in packets median / p95 (ms)',
             _fmt(summary.frame_age_ms_median) + ' / ' + _fmt(summary.frame_age_ms_p95)),
            ('vision frames / camera images', f'{summary.vision_frames} / '
             f'{summary.camera_images} ({_fmt_ratio(summary.vision_processed_ratio)})'),
            ('simulator real-time factor median', _fmt(summary.sim_real_time_factor_median, 3)),
            ('cognitive loop rate median (Hz)', _fmt_map(summary.cognitive_rate_hz_median)),
            ('schema loop rate median (Hz)', _fmt_map(summary.schema_rate_hz_median)),
            ('CPU per node (% of one core)', _fmt_map(summary.node_cpu_percent)),
            ('CPU of the graph (% of one core, 200 % = both)', f'{summary.total_cpu_percent:.0f}'),
            ('node restarts', _fmt_map(summary.restarts) or 'none'),
            ('messages recorded', summary.recorded_messages)]
    lines = ['| what | value |', '|---|---|']
    lines += [f'| {name} | {value} |' for name, value in rows]
    return '\n'.join(lines) + '\n'


def _fmt(value, digits: int = 1) -> str:
    return '-' if value is None else f'{value:.{digits}f}'


def _fmt_ratio(value) -> str:
    return '-' if value is None else f'{value:.1%}'


def _fmt_map(values: dict) -> str:
    return ', '.join(f'{k.strip("/")} {v:.0f}' if isinstance(v, float) else f'{k} {v}'
                     for k, v in sorted(values.items()))

