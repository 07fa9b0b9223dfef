"""Test access to ``qgis_process.bin``: the code is ``tests/support/qgis_process_runner.py``.

The demo (``resources/demo/run_demo.py``) uses the same module, so the private qgis_process
environment (plugin path, profile, ``plugins enable``) is set up by one piece of code. This file
keeps the name the tests import (``from qgis_process_harness import QgisProcess``); conftest
registers the repository as package ``rockgis`` before loading it.
"""

from rockgis_dev.qgis_process_runner import (  # noqa: F401 (re-exported)
    PROVIDER,
    QGIS_PROCESS,
    QgisProcess,
    QgisProcessError,
    Result,
    format_value,
    parameter_args,
    parse_json,
)
