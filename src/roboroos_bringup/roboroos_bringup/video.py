"""The match video: the camera frames the monitor kept (with its overlay), as an animated GIF."""
from pathlib import Path

from PIL import Image as PilImage


def write_video(frames: list, path: Path, rate_hz: float) -> bool:
    if not frames:
        return False
    # a full palette per frame keeps the marker and ball colours a person tells robots apart by
    images = [PilImage.fromarray(f).quantize(colors=256, method=PilImage.Quantize.FASTOCTREE)
              for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=int(1000 / rate_hz), loop=0, optimize=False)
    return True

