"""The Foxglove layout for the live view and a match's MCAP (docs/foxglove_layout.json), built
with foxglove-sdk's layout types so it names the channels live.py serves: the 3D scene with the
flood-fill grid, the camera, the referee and the loop rates and frame ages as plots.

scripts/foxglove_layout.py writes it; a test checks the file in docs/ is what this builds.
"""
import json

import foxglove.layouts as fl

from roboroos_bringup import live
from roboroos_bringup.match_config import GRID_ROBOT_ID
from roboroos_common.field import TEAM_SIZE


def _rates_plot(title: str, field_name: str, extra: list[fl.PlotSeries] = ()) -> fl.PlotPanel:
    series = [fl.PlotSeries(value=f'{live.RATES_TOPIC}.robot_{robot_id}.{field_name}',
                            label=f'robot {robot_id}') for robot_id in range(TEAM_SIZE)]
    return fl.PlotPanel(title=title, config=fl.PlotConfig(paths=series + list(extra)))


def build_layout() -> fl.Layout:
    """Left: the 3D scene over the camera and the referee; right: the plots."""
    title = f"field, robot {GRID_ROBOT_ID}'s flood fill"
    scene_3d = fl.ThreeDeePanel(title=title, config=fl.ThreeDeeConfig(
        follow_tf='field', topics={
            live.SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
            live.GRID_TOPIC: fl.BaseRendererGridTopicSettings(
                visible=True, color_mode='colormap', color_field='value', color_map='turbo',
                min_value=0, max_value=100, explicit_alpha=0.5)}))
    camera = fl.ImagePanel(title='camera with the overlay', config=fl.ImageConfig(
        image_mode=fl.ImageModeConfig(image_topic=live.CAMERA_TOPIC)))
    referee = fl.RawMessagesPanel(title='referee', config=fl.RawMessagesConfig(
        topic_path=live.REFEREE_TOPIC, expansion='all'))
    plots = fl.SplitContainer(direction='column', items=[
        fl.SplitItem(content=_rates_plot('frame age (s)', 'frame_age_s')),
        fl.SplitItem(content=_rates_plot(
            'cognitive loop (Hz)', 'cognitive_rate_hz',
            [fl.PlotSeries(value=f'{live.RATES_TOPIC}.vision_rate_hz', label='vision')])),
        fl.SplitItem(content=_rates_plot('schema loop (Hz)', 'schema_rate_hz')),
        fl.SplitItem(content=fl.PlotPanel(title='score and time left', config=fl.PlotConfig(
            paths=[fl.PlotSeries(value=f'{live.REFEREE_TOPIC}.{name}', label=name)
                   for name in ('score_ours', 'score_theirs', 'time_left_s')]))),
    ])
    left = fl.SplitContainer(direction='column', items=[
        fl.SplitItem(proportion=3, content=scene_3d),
        fl.SplitItem(proportion=2, content=fl.SplitContainer(direction='row', items=[
            fl.SplitItem(proportion=2, content=camera),
            fl.SplitItem(proportion=1, content=referee)]))])
    return fl.Layout(content=fl.SplitContainer(direction='row', items=[
        fl.SplitItem(proportion=3, content=left), fl.SplitItem(proportion=2, content=plots)]))


def layout_json() -> str:
    """The layout as the indented JSON docs/foxglove_layout.json holds."""
    return json.dumps(json.loads(build_layout().to_json()), indent=1) + '\n'
