"""The renderer refuses a Lighting it cannot use, naming the field (issue 20)."""
import numpy as np
import pytest

from roboroos_sim.camera_render import Lighting, RenderError, render_frame


@pytest.mark.parametrize('lighting, field', [
    (Lighting(gradient_ratio=2.5), 'gradient_ratio'),
    (Lighting(level_ratio=float('nan')), 'level_ratio'),
    (Lighting(flicker_ratio=1.0), 'flicker_ratio'),
    (Lighting(noise_std=-1.0), 'noise_std'),
])
def test_renderer_refuses_invalid_lighting_naming_the_field(lighting, field):
    with pytest.raises(RenderError, match=field):
        render_frame([], None, lighting, np.random.default_rng(0))

