"""Development-only code of RockGIS (package ``rockgis_dev``): what the tests, the demo, the
validation script, the documentation generator and the benchmark share, and what the plugin
zip leaves out (``tests/`` is export-ignored).

* ``bootstrap.py``: registers the repository as package ``rockgis`` (and this folder as
  ``rockgis_dev``), whatever the clone's folder is called;
* ``qgis_process_runner.py``: runs ``qgis_process.bin`` against the plugin in a private
  environment;
* ``map_render.py``: the demo's PNG map.
"""
