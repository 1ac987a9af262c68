"""Generated docs stay current: regenerate with ``python -m docs.parameters`` and
``python -m docs.architecture`` after changing the parameters or a module's docstring."""

from __future__ import annotations

from docs.architecture import table as architecture
from docs.parameters import table as parameters

from .conftest import ROOT


def test_the_parameters_table_is_current() -> None:
    assert (ROOT / "docs" / "parameters.md").read_text() == parameters()


def test_the_architecture_doc_is_current() -> None:
    assert (ROOT / "docs" / "architecture.md").read_text() == architecture()
