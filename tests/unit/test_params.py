"""Runtime parameter updates: valid ones applied, invalid or start-up-only ones refused."""
from dataclasses import dataclass
from types import SimpleNamespace

from roboroos_common.params import param, watch_config


@dataclass(frozen=True)
class ExampleConfig:
    rate_hz: float = param(10.0, 'Rate (Hz)')
    scenario: str = param('kickoff', 'Start scenario, fixed at start-up')

    def validate(self) -> list[str]:
        return [] if self.rate_hz > 0.0 else [f'rate_hz {self.rate_hz} must be > 0']


class FakeNode:
    """Just what watch_config uses of a Node: the callback list and a logger."""

    def __init__(self):
        self.callbacks = []
        self.warnings = []

    def add_on_set_parameters_callback(self, callback):
        self.callbacks.append(callback)

    def get_logger(self):
        return SimpleNamespace(warning=self.warnings.append)


def watched(fixed_at_start=()):
    node, state = FakeNode(), {'config': ExampleConfig()}
    watch_config(node, lambda: state['config'], lambda config: state.update(config=config),
                 fixed_at_start)
    (on_set,) = node.callbacks
    return on_set, state, node


def update(on_set, **values):
    return on_set([SimpleNamespace(name=name, value=value) for name, value in values.items()])


def test_a_valid_update_is_applied_and_an_invalid_one_refused_with_the_reason():
    on_set, state, node = watched()
    assert update(on_set, rate_hz=25.0).successful
    assert state['config'].rate_hz == 25.0
    result = update(on_set, rate_hz=-1.0)
    assert not result.successful and 'rate_hz -1.0 must be > 0' in result.reason
    assert state['config'].rate_hz == 25.0 and node.warnings


def test_a_parameter_fixed_at_start_may_be_set_to_its_value_but_not_changed():
    on_set, state, _ = watched(fixed_at_start=('scenario',))
    result = update(on_set, scenario='random', rate_hz=5.0)
    assert not result.successful and result.reason == 'scenario can only be set at start-up'
    assert state['config'] == ExampleConfig()           # nothing of a refused update is applied
    assert update(on_set, scenario='kickoff', rate_hz=5.0).successful
    assert state['config'].rate_hz == 5.0


def test_without_fixed_names_any_valid_change_is_accepted():
    on_set, state, _ = watched()
    assert update(on_set, scenario='random').successful
    assert state['config'].scenario == 'random'
