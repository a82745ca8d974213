"""tools/pin_extras.py: a requirement with an extra pinned beside its plain entry in the lock."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys

import pytest

from helpers import ROOT

LOCK = """\
selenium==4.40.0 \\
    --hash=sha256:aaa
    # via -r requirements.in
urllib3==2.8.0 \\
    --hash=sha256:111 \\
    --hash=sha256:222
    # via
    #   requests
    #   selenium
vrplib==2.2.0 \\
    --hash=sha256:bbb
"""


def load():
    spec = importlib.util.spec_from_file_location("pin_extras", ROOT / "tools" / "pin_extras.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_extra_gets_the_plain_entry_s_version_and_hashes():
    out = load().pin_extra(LOCK, "urllib3[socks]")
    plain = out.index("urllib3==2.8.0")
    extra = out.index("urllib3[socks]==2.8.0")
    assert plain < extra < out.index("vrplib==")
    block = out[extra : out.index("vrplib==")]
    assert block.count("--hash=sha256:111") == 1 and block.count("--hash=sha256:222") == 1
    # Everything that was there is still there, once.
    assert out.count("urllib3==2.8.0") == 1 and out.count("selenium==4.40.0") == 1
    assert out.replace(block, "").replace(out[out.index("# urllib3 twice") : plain], "") == LOCK


def test_twice_is_once():
    module = load()
    once = module.pin_extra(LOCK, "urllib3[socks]")
    assert module.pin_extra(once, "urllib3[socks]") == once


def test_a_package_missing_from_the_lock_is_named():
    with pytest.raises(ValueError, match="requests is not pinned"):
        load().pin_extra(LOCK, "requests[socks]")
    with pytest.raises(ValueError, match="expected name\\[extra\\]"):
        load().pin_extra(LOCK, "urllib3")


def test_the_project_lock_pins_urllib3_with_socks():
    lock = (ROOT / "environment.lock").read_text()
    plain = re.search(r"^urllib3==(\S+) \\\n((?:    --hash.*\n)+)", lock, re.M)
    extra = re.search(r"^urllib3\[socks\]==(\S+) \\\n((?:    --hash.*\n)+)", lock, re.M)
    assert plain and extra and plain.groups() == extra.groups()


def test_the_command_line_rewrites_the_file(tmp_path):
    path = tmp_path / "environment.lock"
    path.write_text(LOCK)
    script = ROOT / "tools" / "pin_extras.py"
    result = subprocess.run([sys.executable, str(script), str(path), "urllib3[socks]"], check=False)
    assert result.returncode == 0
    assert "urllib3[socks]==2.8.0" in path.read_text()
