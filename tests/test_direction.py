"""One definition of whether a metric is better high or low."""

import pytest

from tscobs.direction import HIGHER_IS_BETTER, Direction


def test_each_metric_has_its_direction_and_sign():
    assert Direction.of("return") is Direction.HIGHER
    for metric in ("waiting_time", "delay", "trip_time", "queue"):
        assert Direction.of(metric) is Direction.LOWER
        assert Direction.of(metric).sign * 10.0 > Direction.of(metric).sign * 12.0
    assert Direction.of("return").sign * 12.0 > Direction.of("return").sign * 10.0
    assert Direction.higher_if(True) is Direction.HIGHER
    assert Direction.higher_if(False) is Direction.LOWER
    with pytest.raises(KeyError):
        Direction.of("loss")  # a training diagnostic, not a metric masks are judged by


def test_every_reader_of_the_table_reads_this_one():
    from tscobs.train import summary
    from tscobs.validity import runs

    assert summary.HIGHER_IS_BETTER is HIGHER_IS_BETTER
    assert runs.HIGHER_IS_BETTER is HIGHER_IS_BETTER
