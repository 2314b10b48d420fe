"""`lfd-drake learn`'s options are bounded by the same table as the experiment files' keys."""

from argparse import Namespace

import pytest

from lfd_drake.cli.learn import LEARN_OPTIONS, _check_learn_options
from lfd_drake.experiments.bounds import rule

DEFAULTS = dict(min_components=1, max_components=12, min_stiffness=200.0, max_stiffness=600.0)


@pytest.mark.parametrize("option", sorted(LEARN_OPTIONS))
def test_each_option_has_its_experiment_file_keys_range(option):
    bound = rule(LEARN_OPTIONS[option])
    inside = {**DEFAULTS, option: bound.high}
    if option.startswith("min_"):
        inside[option.replace("min_", "max_")] = bound.high
    _check_learn_options(Namespace(**inside))
    beyond = bound.high * 2 if bound.high > 0 else 1.0
    with pytest.raises(
        ValueError,
        match=rf"--{option.replace('_', '-')}: .* is outside .*"
        rf"\(as {LEARN_OPTIONS[option]} in an experiment file\)",
    ):
        _check_learn_options(Namespace(**{**DEFAULTS, option: beyond}))
