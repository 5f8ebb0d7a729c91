"""The command lines explain themselves: every flag of scripts/match.py, scripts/arena.py,
scripts/tournament.py and the studies has help text, every numeric one its unit and default;
bad values are refused naming the flag and the range, before anything starts."""
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from roboroos_arena import cli as arena_cli
from roboroos_arena import tournament_cli
from roboroos_bringup import match
from roboroos_bringup.flag_types import Bounded

REPO = Path(__file__).resolve().parents[2]
STUDIES = ('eval_navigation', 'eval_kicking', 'eval_latency', 'paired_variants')
UNIT = re.compile(r'\((s|ms|Hz|m|m/s|rad|cells|count|ratio|integer >= 0, no unit|no unit)[,;)]')


def study_parser(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / 'scripts' / f'{name}.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.build_parser()


PARSERS = {'match': match.build_parser, 'arena': arena_cli.build_parser,
           'tournament': tournament_cli.build_parser,
           **{name: (lambda name=name: study_parser(name)) for name in STUDIES}}


@pytest.mark.parametrize('script', sorted(PARSERS))
def test_every_flag_has_help_and_every_numeric_one_its_unit_and_default(script):
    parser = PARSERS[script]()
    flags = [a for a in parser._actions if a.option_strings and a.dest != 'help']
    numeric = [a for a in flags if a.type in (int, float) or isinstance(a.type, Bounded)]
    assert len(numeric) >= 2
    for action in flags:
        assert action.help, f'{script} {action.option_strings[0]} has no help'
        if action.nargs != 0:                 # a value to give: say what holds without it
            assert 'default' in action.help, f'{script} {action.option_strings[0]}: no default'
    for action in numeric:
        assert UNIT.search(action.help), f'{script} {action.option_strings[0]}: no unit in ' \
                                         f'{action.help!r}'


@pytest.mark.parametrize('script', ['match', 'arena', 'tournament', *STUDIES])
def test_help_runs_as_a_user_runs_it(script):
    result = subprocess.run([sys.executable, str(REPO / 'scripts' / f'{script}.py'), '--help'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith('usage:') and 'default' in result.stdout


@pytest.mark.parametrize('flags, named', [
    (['--half-length-s', '-1'], ['--half-length-s', 'must be > 0']),
    (['--look-ahead-cells', '-2'], ['--look-ahead-cells', 'robot_0..4', '0..10']),
    (['--rf-broadcast-loss-ratio', '1.5'], ['--rf-broadcast-loss-ratio', '[0, 1]']),
    (['--seed', '-3'], ['--seed', '>= 0']),
    (['--variant', 'fastest'], ['--variant', "'fastest' is not paper, improved"]),
])
def test_a_bad_value_is_refused_naming_the_flag_before_any_node_starts(flags, named, tmp_path,
                                                                        capsys):
    assert match.main(flags + ['--out', str(tmp_path / 'out')]) == 2
    error = capsys.readouterr().err
    assert all(text in error for text in named), error
    assert not (tmp_path / 'out').exists()


def test_the_arena_names_its_own_flags_too(tmp_path, capsys):
    assert arena_cli.main(['--camera-delay-s', '-1', '--out', str(tmp_path / 'out')]) == 2
    assert '--camera-delay-s: arena: camera_delay_s' in capsys.readouterr().err


def test_a_study_refuses_a_value_out_of_range_naming_the_flag():
    result = subprocess.run([sys.executable, str(REPO / 'scripts' / 'eval_latency.py'),
                             '--delays-ms', '-5'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'argument --delays-ms: -5 is not in [0, 1000]' in result.stderr


def test_the_arena_plays_a_variant_under_the_flags(capsys):
    config = arena_cli.build_config(arena_cli.parse_args(['--variant', 'improved']))
    assert all(r.kick_stop_short and r.motion_mode == 'curve' for r in config.nodes.robots)
    flagged = arena_cli.build_config(arena_cli.parse_args(['--variant', 'improved',
                                                           '--motion-mode', 'paper']))
    assert all(r.motion_mode == 'paper' for r in flagged.nodes.robots)
    assert arena_cli.main(['--variant', 'fastest']) == 2
    assert "--variant: arena: variant: variant 'fastest' is not" in capsys.readouterr().err
