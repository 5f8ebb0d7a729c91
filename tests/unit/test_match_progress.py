"""The match monitor's progress line names the referee's stage (roboroos_bringup.match)."""
from roboroos_bringup.match import stage_name
from roboroos_common.vocabulary import Stage


def test_a_stage_is_printed_by_its_name():
    assert stage_name(Stage.FULL_TIME) == 'FULL_TIME'
    assert stage_name(4) == 'PLAY'


def test_a_value_that_is_no_stage_is_printed_as_a_number():
    # a hostile /referee/state with stage 255 once ended the match with an IndexError
    assert stage_name(255) == '255'
    assert stage_name(7) == '7'
