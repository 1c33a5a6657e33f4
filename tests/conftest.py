"""Fixtures shared by the explorer tests: the committed traces of ``explorer_traces``, loaded once.

It also registers the Hypothesis profile ``mutation`` that ``benchmarks/mutation_check.py``
runs its mutants with (``--hypothesis-profile=mutation``): every property test draws the same
examples in every run, in CI or not. A seed (``--hypothesis-seed``) would not do: where a
``CI`` variable is set, Hypothesis loads its ``ci`` profile, which derandomizes every test,
and then warns that the seed has no effect — an error under this suite's warning filter.
"""

from __future__ import annotations

import pytest
from explorer_traces import fig3_trace, fig4_trace, mincol_trace
from hypothesis import HealthCheck, settings

from namo_edu.trace import SearchTrace

settings.register_profile("mutation", derandomize=True, database=None, deadline=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module")
def fig4() -> SearchTrace:
    """Fig. 4, ``straight``, seed 0 (a module must not modify it)."""
    return fig4_trace()


@pytest.fixture(scope="module")
def fig3() -> SearchTrace:
    """Fig. 3, ``straight``, seed 0."""
    return fig3_trace()


@pytest.fixture(scope="module")
def mincol() -> SearchTrace:
    """The small ``mincol`` run of ``explorer_traces.MINCOL_OPTIONS``."""
    return mincol_trace()
