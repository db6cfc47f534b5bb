"""What the analysis scripts share: the error exit, and running a binutils program for its output."""

import subprocess
import sys


def die(message):
    """Bad input or a tool failure: the message on stderr, exit status 2."""
    print(message, file=sys.stderr)
    raise SystemExit(2)


def run(cmd, who):
    """stdout of `cmd`; a missing program or a failure ends the script through die(), prefixed with `who`."""
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except FileNotFoundError:
        die(f"{who}: tool not found: {cmd[0]}")
    except subprocess.CalledProcessError as err:
        die(f"{who}: {' '.join(cmd)} failed:\n{err.stderr}")
