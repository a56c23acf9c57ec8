"""`python -m app`: serve the robots in robots/ (the same as `pendant serve`)."""

import sys

from app.cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["serve"]))
