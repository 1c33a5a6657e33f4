"""Fixtures shared by the explorer tests: the committed traces of ``explorer_traces``, loaded once."""

from __future__ import annotations

import pytest
from explorer_traces import fig3_trace, fig4_trace, mincol_trace

from namo_edu.trace import SearchTrace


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
