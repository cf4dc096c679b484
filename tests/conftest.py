"""Shared test configuration.

Hypothesis profiles: ``ci`` (derandomised, bounded, no shrinking: what .ci/run uses) and ``dev``
(more examples, shrunk failures). Pick one with HYPOTHESIS_PROFILE; the default is ``ci``. Studies marked ``slow``
run only with ``--run-slow``.
"""

import os

import pytest
from hypothesis import HealthCheck, Phase, settings

# CI reports a failing example as drawn: shrinking and the explain phase once spent 8 minutes on
# one failure (each example is a solver run). ``dev`` shrinks.
settings.register_profile("ci", max_examples=40, derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow], print_blob=True,
                          phases=(Phase.explicit, Phase.reuse, Phase.generate))
settings.register_profile("dev", max_examples=300, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_addoption(parser):
    parser.addoption("--run-slow", action="store_true", help="also run the studies marked slow")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--run-slow"):
        return
    skip = pytest.mark.skip(reason="slow study: run with --run-slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
