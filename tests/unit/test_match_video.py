"""The match video (roboroos_bringup.video): H.264 MP4 written frame by frame, read back with
PyAV, and the GIF highlight cut from it. Synthetic frames: a square moving across the field."""
import numpy as np
from PIL import Image as PilImage

from roboroos_bringup import video

WIDTH_PX, HEIGHT_PX = 752, 434          # the overlay's size: the camera's 376 x 217, doubled


def moving_square(index: int) -> np.ndarray:
    frame = np.full((HEIGHT_PX, WIDTH_PX, 3), (30, 110, 50), np.uint8)
    col = (8 * index) % (WIDTH_PX - 40)
    frame[200:240, col:col + 40] = (255, 255, 0)
    return frame


def write(path, count: int, rate_hz: float = 25.0, camera_hz: float = 25.0):
    writer = video.Mp4Writer(path, rate_hz)
    for index in range(count):
        now_s = 100.0 + index / camera_hz
        if writer.wants(now_s):
            writer.add(moving_square(index), now_s)
    assert writer.close()
    return writer


def test_every_frame_at_25_hz_decodes_with_its_size_and_time(tmp_path):
    writer = write(tmp_path / 'camera.mp4', 50)
    assert writer.frame_count == 50
    frames = list(video.read_frames(tmp_path / 'camera.mp4'))
    assert len(frames) == 50
    assert all(frame.shape == (HEIGHT_PX, WIDTH_PX, 3) for _, frame in frames)
    times_s = [at_s for at_s, _ in frames]
    assert times_s[0] == 0.0 and abs(times_s[-1] - 49 / 25) < 1e-3
    # the square is where it was drawn: H.264 is lossy, not that lossy
    _, frame = frames[10]
    assert frame[220, 80 + 20, 0] > 200 and frame[220, 80 + 20, 2] < 60
    assert (tmp_path / 'camera.mp4').stat().st_size < 100_000   # 2 s of flat colour


def test_a_lower_rate_keeps_every_fifth_frame_and_a_late_one_is_not_lost(tmp_path):
    assert write(tmp_path / 'five.mp4', 50, rate_hz=5.0).frame_count == 10
    writer = video.Mp4Writer(tmp_path / 'jitter.mp4', 25.0)
    for now_s in (0.0, 0.039, 0.041, 0.082, 0.118):   # delivered with jitter, one twice
        if writer.wants(now_s):
            writer.add(moving_square(0), now_s)
    assert writer.frame_count == 4                    # 0.041 came 2 ms after 0.039: dropped
    writer.close()


def test_a_video_without_frames_leaves_no_file(tmp_path):
    writer = video.Mp4Writer(tmp_path / 'none.mp4', 25.0)
    assert not writer.close() and not (tmp_path / 'none.mp4').exists()
    assert not writer.wants(1.0)


def test_the_highlight_gif_is_the_window_around_the_goal_at_half_size(tmp_path):
    write(tmp_path / 'camera.mp4', 25 * 20)                       # 20 s
    count = video.write_highlight_gif(tmp_path / 'camera.mp4', tmp_path / 'goal.gif', 12.0)
    expected = (video.HIGHLIGHT_BEFORE_S + video.HIGHLIGHT_AFTER_S) * video.HIGHLIGHT_RATE_HZ
    assert abs(count - expected) <= 1
    with PilImage.open(tmp_path / 'goal.gif') as gif:
        assert gif.n_frames == count and gif.size == (WIDTH_PX // 2, HEIGHT_PX // 2)
    assert (tmp_path / 'goal.gif').stat().st_size < 3_000_000
    assert video.write_highlight_gif(tmp_path / 'camera.mp4', tmp_path / 'late.gif', 60.0) == 0
