"""The worker side's entry point of distributed runs: it brings the model code to a Dask worker
that has no RockGIS installed.

``rockfall.distributed`` registers this module with cloudpickle as pickled *by value*, so the
functions below travel to the workers with the tasks; they import only the standard library
(inside the functions, so no module of this package is referenced from a worker). The model
code travels as a zip archive of the ``rockfall`` package (and of the raster reader's
module), named by its SHA-256 digest. A worker extracts it once per machine into
``<temp>/rockgis-dask/<digest>`` and imports it from there under digest-qualified names
(``rgcode_<digest>_rockfall``), without touching ``sys.path``:

* a stable folder per code version, so numba's on-disk cache (``cache=True``, in the
  package's ``__pycache__``) is shared by every worker process of the machine and by later
  runs; a zip on ``sys.path`` (what ``Client.upload_file`` does) cannot be cached by numba;
* digest-qualified module names, so two code versions never meet in one worker process and a
  numba cache is never read under another module name than it was written under;
* the archive rides with every task, so a worker that joins (or is restarted) mid-run gets
  the code with its first task.
"""


def _load(digest, archive):
    """Extract the archive (once per machine) and import its packages; returns the prefix of
    the module names."""
    import importlib.util
    import io
    import os
    import shutil
    import sys
    import tempfile
    import zipfile

    tag = "rgcode_" + digest[:16]
    if tag + "_rockfall" in sys.modules:
        return tag
    uid = str(os.getuid()) if hasattr(os, "getuid") else "user"
    parent = os.path.join(tempfile.gettempdir(), "rockgis-dask-" + uid)
    root = os.path.join(parent, digest[:16])
    if not os.path.isdir(root):
        os.makedirs(parent, exist_ok=True)
        tmp = tempfile.mkdtemp(dir=parent, prefix=".extract-")
        with zipfile.ZipFile(io.BytesIO(archive)) as zf:
            zf.extractall(tmp)
        try:
            os.rename(tmp, root)
        except OSError:
            # another worker of this machine extracted it first: use theirs
            shutil.rmtree(tmp, ignore_errors=True)
    for entry in sorted(os.listdir(root)):
        path = os.path.join(root, entry)
        if entry == "rockfall":
            name = tag + "_rockfall"
            spec = importlib.util.spec_from_file_location(
                name, os.path.join(path, "__init__.py"), submodule_search_locations=[path])
        elif entry == "extra":
            for fname in sorted(os.listdir(path)):
                if not fname.endswith(".py"):
                    continue
                name = tag + "_" + fname[:-3]
                if name in sys.modules:
                    continue
                spec = importlib.util.spec_from_file_location(name, os.path.join(path, fname))
                module = importlib.util.module_from_spec(spec)
                sys.modules[name] = module
                spec.loader.exec_module(module)
            continue
        else:
            continue
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return tag


def call(code, target, *args):
    """Run ``target`` = (package, module, function) of the shipped code on this worker:
    package "rockfall" (module inside it) or "extra" (a module shipped beside it). The
    function gets a resolver of such targets as its first argument."""
    import importlib

    digest, archive = code
    tag = _load(digest, archive)

    def resolve(package, module, name):
        full = (tag + "_rockfall." + module if package == "rockfall"
                else tag + "_" + module)
        return getattr(importlib.import_module(full), name)

    return resolve(*target)(resolve, *args)


def versions(names):
    """Versions of the named modules as this worker has them (None: missing), and Python's."""
    import importlib
    import sys

    out = {"python": "%d.%d.%d" % sys.version_info[:3]}
    for name in names:
        try:
            module = importlib.import_module(name)
        except ImportError:
            out[name] = None
            continue
        out[name] = getattr(module, "__version__", None) or getattr(
            module, "VersionInfo", lambda: "?")()
    return out
