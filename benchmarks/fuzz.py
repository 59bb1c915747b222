"""The fuzz run of the input contract: tests/test_fuzz.py with thousands of examples.

Run: python benchmarks/fuzz.py [EXAMPLES_PER_PROPERTY]   (default 1000; three properties)
Each property's examples are drawn at random (not derandomized); any traceback, exit code
other than 0 or 2, multi-line error or file left by a refused command fails the run and
hypothesis prints the smallest failing input.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

if __name__ == "__main__":
    examples = sys.argv[1] if len(sys.argv) > 1 else "1000"
    tests = Path(__file__).resolve().parents[1] / "tests" / "test_fuzz.py"
    start = time.perf_counter()
    env = {**os.environ, "VMGRASP_FUZZ_EXAMPLES": examples}
    code = subprocess.call([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tests)], env=env)
    print(f"{examples} examples per property, exit {code}, {time.perf_counter() - start:.0f} s")
    sys.exit(code)
