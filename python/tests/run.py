"""ctest's entry to the client's tests: pytest on the files named, skipped (exit 77) where python3-pytest
is not installed for this python3."""

import sys
from pathlib import Path

try:
    import pytest
except ImportError:
    print(f"skipped: python3-pytest is not installed for {sys.executable} (apt-get install python3-pytest "
          "python3-pandas python3-matplotlib; setup.sh does)")
    sys.exit(77)

here = Path(__file__).resolve().parent
# No .pytest_cache in the source tree; rootdir here, so that no configuration above it applies.
sys.exit(pytest.main(["-p", "no:cacheprovider", "-q", "--rootdir", str(here),
                      *[str(here / name) for name in sys.argv[1:]]]))
