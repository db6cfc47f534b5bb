"""Runs one unittest class for ctest: exit 0 when all passed, 1 on a failure, and 77 (ctest SKIP_RETURN_CODE)
when a test was skipped, so a skip shows up as "Skipped" with its reason instead of passing silently."""

import sys
import unittest

SKIPPED = 77


def main(suite_name: str) -> int:
    suite = unittest.defaultTestLoader.loadTestsFromName(suite_name)
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    if not result.wasSuccessful():
        return 1
    return SKIPPED if result.skipped else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
