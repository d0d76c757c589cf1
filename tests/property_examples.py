"""How many examples a property test runs: its own count, capped under the "mutation" profile.

A test's own ``settings(max_examples=...)`` wins over the loaded hypothesis profile (hypothesis
applies a profile only to the settings a test leaves unset), so a test that asks for more
examples than the default writes its count as ``settings(max_examples=examples(150), ...)``.
Under ``HYPOTHESIS_PROFILE=mutation`` (tools/mutation.py) that is at most the profile's
``max_examples`` (25, tests/conftest.py): one pass over a module then takes minutes. Under the
``ci`` and ``dev`` profiles it is the test's own count.
"""

from __future__ import annotations

import os

from hypothesis import settings

#: The profiles whose ``max_examples`` caps every test's own count.
CAPPING = ("mutation",)


def examples(n: int) -> int:
    """``n``, or the capping profile's ``max_examples`` if that is smaller and it is loaded."""
    profile = os.environ.get("HYPOTHESIS_PROFILE", "ci")
    if profile in CAPPING:
        return min(n, settings.get_profile(profile).max_examples)
    return n
