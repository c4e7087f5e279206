"""Hard cases and fuzzing: numerical edge cases stay finite, bad input gets a clear error.

One module per area (``test_<area>_hard.py`` for the numerics, ``test_fuzz_<parser>.py`` for
the parsers). Every property test runs under the hypothesis profile chosen in
``tests/conftest.py``:

``ci`` (the default)
    40 examples per test, derandomized (the same examples on every run, no example database
    needed), no per-example deadline. The whole ``tests/hardcases`` folder runs in well under
    three minutes on two cores::

        pytest tests/hardcases tests/test_cli_errors.py tests/test_atomic_output.py

``thorough``
    2000 random examples per test (new ones on every run, failures saved in the local
    ``.hypothesis/`` database and replayed first next time). Run it before a release or after
    touching a numerical routine; expect tens of minutes::

        HYPOTHESIS_PROFILE=thorough pytest tests/hardcases

Hangs are caught independently of the profile: every parser call runs under a wall-clock
alarm (:func:`tests.hardcases._guards.time_limit`), so an input that loops forever fails the
test instead of stalling the run.
"""
