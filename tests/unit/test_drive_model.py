"""The motor model read backwards (drive_model.SettledResponse) against the model itself.

The settled speeds and turn rates are found by integrating DriveModel's floor forces for one
robot on an open plane (no pymunk: straight runs and turns on the spot need no collisions),
the same holds that scripts/measure_opponent_drive.py makes in roboroos_sim.world.
"""
import pytest

from roboroos_sim import drive_model

RESPONSES = {'field': (drive_model.FIELD_ROBOT, drive_model.FIELD_ROBOT_RESPONSE),
             'goalkeeper': (drive_model.GOALKEEPER, drive_model.GOALKEEPER_RESPONSE)}


def settle(spec: drive_model.RobotSpec, left_pwm: float, right_pwm: float,
           seconds: float = 4.0, step_s: float = 0.001) -> tuple[float, float]:
    """(forward speed m/s, turn rate rad/s) after holding the PWM for seconds from rest."""
    model = drive_model.DriveModel(spec)
    vx_mps = wz_radps = left_radps = right_radps = 0.0
    for _ in range(round(seconds / step_s)):
        force_x, _, torque, left_radps, right_radps, _, _ = model.step(
            vx_mps, 0.0, wz_radps, left_radps, right_radps, left_pwm, right_pwm, step_s)
        vx_mps += force_x / spec.mass_kg * step_s
        wz_radps += torque / spec.moment_kgm2 * step_s
    return vx_mps, wz_radps


@pytest.mark.parametrize('kind', RESPONSES)
def test_settled_speed_is_the_motor_models(kind):
    spec, response = RESPONSES[kind]
    for pwm in (0.2, 0.5, 1.0):
        speed_mps, _ = settle(spec, pwm, pwm)
        assert response.settled_speed_mps(pwm) == pytest.approx(speed_mps, rel=0.01), pwm


@pytest.mark.parametrize('kind', RESPONSES)
def test_settled_turn_rate_is_the_motor_models(kind):
    spec, response = RESPONSES[kind]
    for pwm in (0.3, 0.7, 1.0):
        if pwm < response.turn_deadband_ratio + 0.1:
            continue                  # near the deadband (the keeper's is 0.5) 1 % is too tight
        _, turn_radps = settle(spec, -pwm, pwm)
        assert response.settled_turn_radps(pwm) == pytest.approx(turn_radps, rel=0.01), pwm


@pytest.mark.parametrize('kind', RESPONSES)
def test_feed_forward_inverts_the_settled_response(kind):
    _, model = RESPONSES[kind]
    for speed in (-1.5, -0.4, 0.05, 0.5, 2.0):
        left, right = model.pwm_for(speed, 0.0)
        assert left == right
        assert model.settled_speed_mps(left) == pytest.approx(speed)
    for turn in (-6.0, -1.0, 0.5, 4.0):
        left, right = model.pwm_for(0.0, turn)
        differential = (right - left) / 2.0
        assert model.settled_turn_radps(differential) == pytest.approx(turn)
    assert model.pwm_for(0.0, 0.0) == (0.0, 0.0)
