"""`make package`: the zip QGIS installs holds the plugin, not the development files."""

import configparser
import pathlib
import shutil
import subprocess
import zipfile

import pytest

from rockgis_dev.qgis_process_runner import QgisProcess

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent


def _version():
    meta = configparser.ConfigParser(interpolation=None)
    meta.read(REPO_ROOT / "metadata.txt", encoding="utf-8")
    return meta["general"]["version"]


@pytest.fixture(scope="module")
def package_zip(tmp_path_factory):
    if not (REPO_ROOT / ".git").exists() or shutil.which("git") is None:
        pytest.skip("not a git checkout: `make package` archives the committed tree")
    dist = tmp_path_factory.mktemp("dist")
    proc = subprocess.run(["make", "-s", "-C", str(REPO_ROOT), "package", "DIST=" + str(dist)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    path = dist / "rockgis-{}.zip".format(_version())
    assert path.is_file(), sorted(p.name for p in dist.iterdir())
    return path


def test_zip_holds_the_plugin_only(package_zip):
    with zipfile.ZipFile(package_zip) as zf:
        names = zf.namelist()
    assert "rockgis/metadata.txt" in names
    assert "rockgis/__init__.py" in names
    assert "rockgis/resources/icons/rockgis.svg" in names
    assert "rockgis/processing_provider/provider.py" in names
    assert "rockgis/rockfall/__init__.py" in names
    assert all(n.startswith("rockgis/") for n in names)
    for unwanted in ("rockgis/tests/", "rockgis/Makefile", "rockgis/.ci/", "rockgis/docs/",
                     "rockgis/setup.cfg", "rockgis/.gitattributes", "rockgis/.gitignore"):
        assert not any(n == unwanted or n.startswith(unwanted) for n in names), unwanted
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)


def test_zip_metadata_version(package_zip):
    with zipfile.ZipFile(package_zip) as zf:
        text = zf.read("rockgis/metadata.txt").decode("utf-8")
    meta = configparser.ConfigParser(interpolation=None)
    meta.read_string(text)
    assert meta["general"]["version"] == _version()
    assert package_zip.name == "rockgis-{}.zip".format(meta["general"]["version"])


#: What QGIS's plugin manager reads to list and load a plugin (pyplugin_installer's
#: getInstalledPlugin needs version; the rest is shown to the user).
REQUIRED_METADATA = ("name", "description", "about", "version", "qgisMinimumVersion", "author")

#: Contact fields that must be true or absent: there is no public repository, tracker, home
#: page or address yet (the ones once given, github.com/rockgis/rockgis and
#: rockgis@example.org, did not exist).
CONTACT_METADATA = ("email", "homepage", "tracker", "repository")


def test_metadata_holds_what_qgis_needs_and_no_made_up_contact():
    meta = configparser.ConfigParser(interpolation=None)
    meta.read(REPO_ROOT / "metadata.txt", encoding="utf-8")
    general = meta["general"]
    assert [key for key in REQUIRED_METADATA if not general.get(key, "").strip()] == []
    assert [key for key in CONTACT_METADATA if key in general] == []


def test_unpacked_zip_loads_in_qgis_process(package_zip, tmp_path):
    qp = QgisProcess(tmp_path / "qp", plugin_source=None)
    with zipfile.ZipFile(package_zip) as zf:
        zf.extractall(qp.plugins_dir)
    assert (pathlib.Path(qp.plugins_dir) / "rockgis" / "metadata.txt").is_file()
    qp.enable()
    assert "rockgis" in qp.loaded_plugins()
