"""The ``movplan`` command line: the shell over the core, the recorder and replay (the only
package that may import all three). Bad input is one clear line on stderr and exit 2.

One module per command group: ``scenes``, ``planning``, ``logs``, ``suites``; ``app`` holds
what they share and ``main`` the entry point.
"""

from .main import main
from .planning import result_to_json, summary

__all__ = ["main", "result_to_json", "summary"]
