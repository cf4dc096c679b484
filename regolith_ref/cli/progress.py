"""Progress bars of the ``regolith`` command (tqdm), drawn on a terminal only.

A run's bar shows the time reached of t_end, the steps taken and the moving mass fraction; a
sweep's the points finished of all, a DE run's the share of its steps done. Each is shown only where ``stream`` (stderr) is a terminal
and ``--quiet`` is not given, so that logs and pipes stay clean; a bar is cleared when it ends,
also when the command is interrupted, so that the one-line messages after it start a clean line.
"""

import contextlib
import sys

from tqdm import tqdm


def shown(quiet, stream=None):
    """Whether a bar is drawn: on a terminal, without ``--quiet``."""
    stream = sys.stderr if stream is None else stream
    return not quiet and stream.isatty()


@contextlib.contextmanager
def run_bar(controller, t_end, quiet=False, stream=None):
    """Within: ``controller.progress`` draws the bar of a one-scene run (``solver.runner``); the
    steps and the moving fraction are read from the controller as each step ends."""
    if not shown(quiet, stream):
        yield
        return
    bar = tqdm(total=float(t_end), unit="t", leave=False, file=stream or sys.stderr, dynamic_ncols=True,
               bar_format="t = {n:.4g} of {total:.4g} |{bar}|{postfix} [{elapsed}<{remaining}]")

    def update(fraction):
        bar.n = fraction * float(t_end)
        bar.set_postfix_str(f"steps {int(controller.steps[0])}, moving {controller.moving_now[0]:.3g}",
                            refresh=False)
        bar.update(0)  # redraws at most every bar.mininterval seconds

    controller.progress = update
    try:
        yield
    finally:
        controller.progress = None
        bar.close()


def sweep_bar(points, quiet=False, stream=None):
    """Within: a ``progress(fraction)`` callback drawing a sweep's points finished, or None."""
    return fraction_bar(points, "point", quiet, stream)


@contextlib.contextmanager
def fraction_bar(total, unit, quiet=False, stream=None):
    """Within: a ``progress(fraction)`` callback drawing ``fraction × total`` ``unit``s done (a
    sweep's points, a DE run's steps), or None where no bar is shown."""
    if not shown(quiet, stream):
        yield None
        return
    bar = tqdm(total=total, unit=unit, leave=False, file=stream or sys.stderr, dynamic_ncols=True)

    def update(fraction):
        bar.n = round(fraction * total)
        bar.update(0)

    try:
        yield update
    finally:
        bar.close()
