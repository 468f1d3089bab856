import subprocess
import sys

import smsdem


def test_version_and_help():
    out = subprocess.run([sys.executable, "-m", "smsdem", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"smsdem {smsdem.__version__}"
    out = subprocess.run(["smsdem", "--help"], capture_output=True, text=True, check=True)
    assert "usage: smsdem" in out.stdout
