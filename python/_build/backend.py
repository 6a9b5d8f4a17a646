"""A PEP 517 build backend for the pure-Python binding, with nothing to fetch: a wheel is a
zip of the package with its METADATA, WHEEL and RECORD (PEP 427, PEP 376), and the project's
name and version are read from pyproject.toml's [project] table."""

import base64
import hashlib
import os
import re
import zipfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _project():
    text = open(os.path.join(HERE, "pyproject.toml"), encoding="utf-8").read()
    table = text.split("[project]", 1)[1]
    get = lambda key: re.search(r'^%s\s*=\s*"([^"]*)"' % key, table, re.M).group(1)
    return get("name"), get("version"), get("description")


def _files():
    root = os.path.join(HERE, "bubblecast")
    for d, _, names in sorted(os.walk(root)):
        for n in sorted(names):
            if n.endswith(".py"):
                full = os.path.join(d, n)
                yield full, os.path.relpath(full, HERE).replace(os.sep, "/")


def _record_line(arc, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (arc, digest, len(data))


def _wheel(directory, editable=False):
    name, version, summary = _project()
    dist = "%s-%s" % (name, version)
    path = os.path.join(directory, dist + "-py3-none-any.whl")
    info = dist + ".dist-info"
    metadata = ("Metadata-Version: 2.1\nName: %s\nVersion: %s\nSummary: %s\nLicense: MIT\n"
                "Requires-Python: >=3.9\nRequires-Dist: numpy\n" % (name, version, summary))
    wheel = ("Wheel-Version: 1.0\nGenerator: bubblecast-backend\nRoot-Is-Purelib: true\n"
             "Tag: py3-none-any\n")
    records = []
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        if editable:
            data = (HERE + "\n").encode()
            z.writestr("bubblecast.pth", data)
            records.append(_record_line("bubblecast.pth", data))
        else:
            for full, arc in _files():
                data = open(full, "rb").read()
                z.writestr(arc, data)
                records.append(_record_line(arc, data))
        for arc, text in ((info + "/METADATA", metadata), (info + "/WHEEL", wheel)):
            z.writestr(arc, text)
            records.append(_record_line(arc, text.encode()))
        records.append(info + "/RECORD,,")
        z.writestr(info + "/RECORD", "\n".join(records) + "\n")
    return os.path.basename(path)


def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_editable(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    return _wheel(wheel_directory)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    return _wheel(wheel_directory, editable=True)
