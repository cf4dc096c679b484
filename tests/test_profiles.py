"""The test suite's own settings (tests/conftest.py)."""


def test_the_ci_hypothesis_profile_is_bounded_and_does_not_shrink():
    """A failing property test must report quickly in CI (each example is a solver run)."""
    from hypothesis import Phase, settings

    ci = settings.get_profile("ci")
    assert ci.derandomize and ci.max_examples <= 40 and Phase.shrink not in ci.phases and Phase.explain not in ci.phases
